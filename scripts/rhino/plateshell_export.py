# plateshell_export.py: write the selected surface as plateshell NURBS JSON (Rhino 7/8).
import json
import rhinoscriptsyntax as rs

obj = rs.GetObject("Surface to export", rs.filter.surface, preselect=True)
face = rs.coercebrep(obj).Faces[0]
srf = face.UnderlyingSurface().ToNurbsSurface()   # untrimmed: plateshell uses the whole patch

def full_knots(knots):
    k = [knots[i] for i in range(knots.Count)]
    return [k[0]] + k + [k[-1]]                    # add back the superfluous end knots

points, weights = [], []
for i in range(srf.Points.CountU):                 # i along u
    prow, wrow = [], []
    for j in range(srf.Points.CountV):             # j along v
        cp = srf.Points.GetControlPoint(i, j)
        p = cp.Location                            # Euclidean location
        prow.append([p.X, p.Y, p.Z])
        wrow.append(cp.Weight)
    points.append(prow)
    weights.append(wrow)

data = {
    "degree_u": srf.Degree(0), "degree_v": srf.Degree(1),
    "knots_u": full_knots(srf.KnotsU), "knots_v": full_knots(srf.KnotsV),
    "control_points": points, "weights": weights,
}
path = rs.SaveFileName("Save NURBS JSON", "JSON (*.json)|*.json||")
if path:
    with open(path, "w") as f:
        json.dump(data, f)
    print("wrote %s (units: %s)" % (path, rs.UnitSystemName()))
