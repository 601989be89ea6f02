//! The page drawings of `assembly.pdf`: cover, ornament, assembly map, panel drawings and
//! sheet layouts. A [`Plan`] lists the pages and draws any one of them on demand (so the
//! pages can be drawn in parallel and never all be held at once); the title blocks are added
//! by the caller.

use super::canvas::{
    fit_scale, scale_text, stroke_form, text_width, Align, Canvas, Fit, Form, Rgb3, Stroke, BLACK,
    FRONT_FILL, GREY, HIGHLIGHT,
};
use super::view::{best_view, draw_shell, shell_bounds, Labels, View};
use super::{AssemblyInput, Frame, PageDraft};
use crate::export::num::fixed;
use crate::fabricate::Joint;
use crate::fabricate::{PlateSummary, Plates};
use crate::geom::{bounds, deepest_point};
use crate::labels::{panel_label, sheet_label};
use crate::nest::{sheet_drawings, DrawnPart, Layout, SheetDrawing};
use crate::ornament::FlatOrnament;
use glam::DVec2;
use std::collections::HashMap;

/// Space kept around a panel drawing for the edge texts, paper mm.
const EDGE_TEXT_ROOM_MM: f64 = 7.0;
/// Edge text size on panel drawings, mm (about 6 pt: the smallest a crew reads on site).
const EDGE_TEXT_MM: f64 = 2.1;
/// Panel labels on sheet layouts: at most this size, mm (a title's size: larger ones would
/// outweigh the drawing), ...
const SHEET_LABEL_MAX_MM: f64 = 5.0;
/// ... and at least this, mm (about 4 pt: still legible on a printed A3 sheet; a part too
/// small for it gets its label over its outline, drawn on top).
const SHEET_LABEL_MIN_MM: f64 = 1.4;
/// Share of the part's largest inscribed circle a sheet label's box may reach to: a margin for
/// the outline's stroke.
const SHEET_LABEL_FILL: f64 = 0.9;
/// Cells per panel page for growing panel counts: few large drawings for small shells, a
/// denser grid so a 1000-panel shell stays at a few dozen pages.
const PANEL_GRIDS_A3: [(usize, [usize; 2]); 3] = [(0, [3, 2]), (60, [4, 3]), (300, [6, 4])];
/// The same on A4 (a quarter less room per page).
const PANEL_GRIDS_A4: [(usize, [usize; 2]); 3] = [(0, [2, 2]), (60, [3, 2]), (300, [4, 3])];

/// Fill colours of the ornament cells by symmetry copy (cycled); added seeds are grey.
const ORNAMENT_PALETTE: [Rgb3; 8] = [
    [0.55, 0.83, 0.78],
    [1.0, 1.0, 0.70],
    [0.75, 0.73, 0.85],
    [0.98, 0.50, 0.45],
    [0.50, 0.69, 0.83],
    [0.99, 0.71, 0.38],
    [0.70, 0.87, 0.41],
    [0.99, 0.80, 0.90],
];
const ORNAMENT_ADDED: Rgb3 = [0.85, 0.85, 0.85];
/// Fill of an unbuildable panel's drawing: pale red, so its edge notes stay legible.
const REJECTED_FILL: Rgb3 = [0.98, 0.80, 0.80];

/// One page of the document.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Page {
    /// Project, totals and the axonometric view.
    Cover,
    /// The flat ornament beside a small view of the shell.
    Ornament,
    /// Top view and two elevations, every panel labelled.
    Map,
    /// The `n`-th page of panel drawings.
    Panels(usize),
    /// The layout of the `n`-th used sheet.
    Sheet(usize),
}

/// Every page of the document, in order, drawn on demand, and the form XObjects they place.
#[derive(Debug)]
pub struct Plan<'a> {
    input: AssemblyInput<'a>,
    frame: Frame,
    pages: Vec<Page>,
    cells: Cells,
    sheets: Vec<SheetDrawing>,
    /// The forms by name.
    pub forms: Vec<(String, Form)>,
}

impl<'a> Plan<'a> {
    /// The pages of `input` on pages of `frame`.
    pub fn new(input: &AssemblyInput<'a>, frame: &Frame) -> Self {
        let mut pages = vec![Page::Cover];
        if input.ornament.is_some() {
            pages.push(Page::Ornament);
        }
        pages.push(Page::Map);
        let cells = Cells::new(input, frame);
        let count = input.plates.plates.len();
        pages.extend((0..count.div_ceil(cells.per_page())).map(Page::Panels));
        let sheets = match input.layout {
            Some(l) => {
                let labels: Vec<String> = (0..count).map(panel_label).collect();
                sheet_drawings(l, input.plates, &labels)
            }
            None => Vec::new(),
        };
        pages.extend((0..sheets.len()).map(Page::Sheet));
        let forms = cells
            .locator
            .as_ref()
            .map(|l| (RIM_FORM.to_string(), l.form(input.plates)))
            .into_iter()
            .collect();
        Plan {
            input: *input,
            frame: *frame,
            pages,
            cells,
            sheets,
            forms,
        }
    }

    /// The number of pages.
    pub fn page_count(&self) -> usize {
        self.pages.len()
    }

    /// Draws the `i`-th page (from 0); `None` past the last.
    pub fn draw(&self, i: usize) -> Option<PageDraft> {
        let (input, frame) = (&self.input, &self.frame);
        Some(match *self.pages.get(i)? {
            Page::Cover => cover(input, frame),
            Page::Ornament => ornament_page(input.plates, input.ornament?, frame),
            Page::Map => assembly_map(input.plates, frame),
            Page::Panels(n) => panel_page(input, frame, &self.cells, n),
            Page::Sheet(n) => sheet_page(input.layout?, n, self.sheets.get(n)?, frame),
        })
    }
}

/// Draws the shell in `view` fitted into the box at a standard scale; returns the scale n.
fn shell_view(
    c: &mut Canvas,
    plates: &Plates,
    view: &View,
    at: DVec2,
    room: DVec2,
    labels: Labels,
    n: Option<f64>,
) -> f64 {
    let (lo, hi) = shell_bounds(&plates.mesh, view);
    let n = n.unwrap_or_else(|| fit_scale(hi - lo, room));
    let fit = Fit::centred(lo, hi, at, room, n);
    draw_shell(c, &plates.mesh, view, &fit, labels, &plates.gate, 0.18);
    n
}

fn cover(input: &AssemblyInput, frame: &Frame) -> PageDraft {
    let mut c = Canvas::default();
    let p = input.plates;
    let s = &p.summary;
    let t = input.title;
    let left = frame.at + DVec2::new(6.0, frame.room.y - 14.0);
    c.text(left, 9.0, &t.project, Align::Left, true);
    c.text(
        left - DVec2::new(0.0, 8.0),
        4.0,
        "Assembly sheets",
        Align::Left,
        false,
    );
    let sheets = input.layout.map_or("-".to_string(), |l| {
        let mut text = l.summary.sheets_used.to_string();
        if l.summary.interrupted {
            text.push_str(" (nesting interrupted: the best layout so far)");
        }
        text
    });
    let utilization = input.layout.map_or("-".to_string(), |l| {
        format!("{:.1} %", 100.0 * l.summary.utilization)
    });
    let rows = [
        ("Date", t.date.clone()),
        ("Revision", t.revision.clone()),
        ("Client", t.client.clone()),
        ("Panels", p.plates.len().to_string()),
        ("Sheets", sheets),
        ("Area (outer faces)", format!("{:.2} m²", s.area_outer_m2)),
        ("Volume", format!("{:.3} m³", s.volume_m3)),
        ("Mass", format!("{:.0} kg", s.mass_kg)),
        ("Utilization", utilization),
        (
            "Material",
            format!("{}, {:.0} mm", s.material, s.thickness_mm),
        ),
        ("Joint", s.joint.to_string()),
        ("Bevels, interior", bevel_range(s, s.bevel_deg)),
        ("Bevels, boundary", bevel_range(s, s.boundary_bevel_deg)),
        ("Saw tilt, max", format!("{:.1}°", s.max_tilt_deg)),
        ("Unbuildable", p.gate.rejected_count().to_string()),
    ];
    let mut y = left.y - 22.0;
    for (k, v) in rows {
        c.text(DVec2::new(left.x, y), 3.2, k, Align::Left, false);
        c.text(DVec2::new(left.x + 52.0, y), 3.2, &v, Align::Left, true);
        y -= 6.0;
    }
    rejected_list(&mut c, p, DVec2::new(left.x, y - 2.0), frame.at.y + 6.0);
    let view_at = frame.at + DVec2::new(frame.room.x * 0.34, 0.0);
    let room = DVec2::new(frame.room.x * 0.66, frame.room.y - 8.0);
    let axo = View::axonometric();
    let n = shell_view(&mut c, p, &axo, view_at, room, Labels::Facing(0.2), None);
    c.text(
        view_at + DVec2::new(room.x / 2.0, room.y + 2.0),
        3.0,
        &format!(
            "{}, {}, labels on the panels facing the viewer",
            axo.name,
            scale_text(n)
        ),
        Align::Centre,
        false,
    );
    PageDraft {
        canvas: c,
        title: "Cover".to_string(),
        scale: scale_text(n),
    }
}

/// A bevel range `[min, median, max]` as the cover shows it; square joints cut at 0°.
fn bevel_range(s: &PlateSummary, range: [f64; 3]) -> String {
    if s.joint == Joint::Square.name() {
        return "0° (square joints)".to_string();
    }
    format!(
        "{:.1}° / {:.1}° / {:.1}° (min / median / max)",
        range[0], range[1], range[2]
    )
}

/// Size of the cover's list of unbuildable panels, mm.
const REJECTED_TEXT_MM: f64 = 2.8;

/// Lists the unbuildable panels in red from `at` down to `bottom`: label and reason, one per
/// line, the rest counted on the last line.
fn rejected_list(c: &mut Canvas, plates: &Plates, at: DVec2, bottom: f64) {
    let ids = plates.gate.rejected_ids();
    if ids.is_empty() {
        return;
    }
    let line = REJECTED_TEXT_MM * 1.5;
    let title = "Unbuildable panels: not nested, not cut (panels.csv, report.json)";
    c.text_in(HIGHLIGHT, at, REJECTED_TEXT_MM, title, Align::Left, true);
    let room = ((at.y - bottom) / line).floor().max(1.0) as usize - 1;
    let shown = if ids.len() <= room {
        ids.len()
    } else {
        room.saturating_sub(1)
    };
    let mut y = at.y - line;
    for &id in &ids[..shown] {
        let reason = plates
            .gate
            .reason(id)
            .map(|r| r.to_string())
            .unwrap_or_default();
        let text = format!("{}  {reason}", panel_label(id));
        c.text_in(
            HIGHLIGHT,
            DVec2::new(at.x, y),
            REJECTED_TEXT_MM,
            &text,
            Align::Left,
            false,
        );
        y -= line;
    }
    if shown < ids.len() {
        let more = format!("… and {} more", ids.len() - shown);
        c.text_in(
            HIGHLIGHT,
            DVec2::new(at.x, y),
            REJECTED_TEXT_MM,
            &more,
            Align::Left,
            false,
        );
    }
}

fn ornament_page(plates: &Plates, o: &FlatOrnament, frame: &Frame) -> PageDraft {
    let mut c = Canvas::default();
    let d = o.domain;
    let room = DVec2::new(frame.room.x * 0.62, frame.room.y - 10.0);
    let fit = Fit::exact(
        DVec2::new(d.u[0], d.v[0]),
        DVec2::new(d.u[1], d.v[1]),
        frame.at,
        room,
    );
    for cell in &o.cells {
        let fill = if cell.copy >= o.copies {
            ORNAMENT_ADDED
        } else {
            ORNAMENT_PALETTE[cell.copy % ORNAMENT_PALETTE.len()]
        };
        c.polygon(
            &fit.map_all(&cell.polygon),
            Some(fill),
            Some(Stroke::solid(GREY, 0.15)),
        );
    }
    if let Some(region) = &o.region {
        c.polygon(
            &fit.map_all(region),
            None,
            Some(Stroke::dashed(HIGHLIGHT, 0.4, 2.0, 1.0)),
        );
    }
    let domain = [
        DVec2::new(d.u[0], d.v[0]),
        DVec2::new(d.u[1], d.v[0]),
        DVec2::new(d.u[1], d.v[1]),
        DVec2::new(d.u[0], d.v[1]),
    ];
    c.polygon(
        &fit.map_all(&domain),
        None,
        Some(Stroke::solid(BLACK, 0.35)),
    );
    c.text(
        frame.at + DVec2::new(room.x / 2.0, room.y + 3.0),
        3.0,
        &format!(
            "flat ornament: {} seeds in the uv domain (as ornament.svg)",
            o.seeds.len()
        ),
        Align::Centre,
        false,
    );
    let at = frame.at + DVec2::new(room.x + 8.0, frame.room.y * 0.25);
    let small = DVec2::new(frame.room.x - room.x - 8.0, frame.room.y * 0.5);
    let n = shell_view(
        &mut c,
        plates,
        &View::axonometric(),
        at,
        small,
        Labels::None,
        None,
    );
    c.text(
        at + DVec2::new(small.x / 2.0, small.y + 3.0),
        3.0,
        &format!("the shell, {}", scale_text(n)),
        Align::Centre,
        false,
    );
    PageDraft {
        canvas: c,
        title: "Flat ornament".to_string(),
        scale: format!("uv; shell {}", scale_text(n)),
    }
}

fn assembly_map(plates: &Plates, frame: &Frame) -> PageDraft {
    let mut c = Canvas::default();
    let views = [View::top(), View::front(), View::side()];
    let half = DVec2::new(frame.room.x / 2.0 - 4.0, frame.room.y - 8.0);
    let quarter = DVec2::new(half.x, frame.room.y / 2.0 - 10.0);
    let boxes = [
        (frame.at, half),
        (
            frame.at + DVec2::new(half.x + 8.0, quarter.y + 14.0),
            quarter,
        ),
        (frame.at + DVec2::new(half.x + 8.0, 0.0), quarter),
    ];
    // One scale for all three views, so they can be measured against each other.
    let n = views
        .iter()
        .zip(&boxes)
        .map(|(v, (_, room))| {
            let (lo, hi) = shell_bounds(&plates.mesh, v);
            fit_scale(hi - lo, *room)
        })
        .fold(1.0, f64::max);
    // Each panel is labelled in the view it faces most; a panel facing none (hanging down)
    // is labelled in the top view.
    let best = best_view(&plates.mesh, &views, 0.0);
    for (i, (v, (at, room))) in views.iter().zip(&boxes).enumerate() {
        let mask: Vec<bool> = best.iter().map(|b| b.unwrap_or(0) == i).collect();
        shell_view(&mut c, plates, v, *at, *room, Labels::Only(&mask), Some(n));
        c.text(
            *at + DVec2::new(room.x / 2.0, room.y + 2.0),
            3.0,
            v.name,
            Align::Centre,
            true,
        );
    }
    PageDraft {
        canvas: c,
        title: "Assembly map".to_string(),
        scale: scale_text(n),
    }
}

/// The name of the locator's rim form.
const RIM_FORM: &str = "Rim";

/// The shell's rim (its boundary edges) chained into paths, in real mm of `view`'s screen.
fn rim_paths(plates: &Plates, view: &View) -> Vec<Vec<DVec2>> {
    let mesh = &plates.mesh;
    let rim: Vec<[usize; 2]> = mesh
        .edges
        .iter()
        .filter(|e| e.panels.len() == 1)
        .map(|e| e.vertices)
        .collect();
    let mut at: HashMap<usize, Vec<usize>> = HashMap::new();
    for (i, e) in rim.iter().enumerate() {
        for v in e {
            at.entry(*v).or_default().push(i);
        }
    }
    let mut used = vec![false; rim.len()];
    let mut paths = Vec::new();
    for start in 0..rim.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let mut chain = rim[start].to_vec();
        // Extend from the tail while an unused rim edge continues it.
        while let Some(&next) = chain
            .last()
            .and_then(|v| at.get(v))
            .and_then(|es| es.iter().find(|&&e| !used[e]))
        {
            used[next] = true;
            let [a, b] = rim[next];
            let tail = chain.last().copied().unwrap_or(a);
            chain.push(if a == tail { b } else { a });
        }
        paths.push(
            chain
                .iter()
                .map(|&v| view.project(mesh.vertices[v].point))
                .collect(),
        );
    }
    paths
}

/// The locator: the shell's rim in the axonometric view with one panel highlighted. The rim,
/// not every panel, keeps a 1000-panel shell's PDF small; drawn once as the form [`RIM_FORM`]
/// and placed in every cell, it keeps a 100 000-panel one small.
#[derive(Debug)]
struct Locator {
    view: View,
    /// The view fitted into the locator box, its lower-left corner at the origin.
    fit: Fit,
    /// The locator box, mm.
    room: DVec2,
}

impl Locator {
    fn new(plates: &Plates, room: DVec2) -> Self {
        let view = View::axonometric();
        let (lo, hi) = shell_bounds(&plates.mesh, &view);
        Locator {
            view,
            fit: Fit::exact(lo, hi, DVec2::ZERO, room),
            room,
        }
    }

    /// The rim, drawn once for every locator.
    fn form(&self, plates: &Plates) -> Form {
        let paths: Vec<Vec<DVec2>> = rim_paths(plates, &self.view)
            .iter()
            .map(|p| self.fit.map_all(p))
            .collect();
        stroke_form(&paths, Stroke::solid(GREY, 0.15), self.room)
    }

    /// The locator of `panel` with its box's lower-left corner at `at`.
    fn draw(&self, c: &mut Canvas, plates: &Plates, panel: usize, at: DVec2) {
        let mesh = &plates.mesh;
        c.place(RIM_FORM, at);
        let pts: Vec<DVec2> = mesh.panels[panel]
            .vertices
            .iter()
            .map(|&v| at + self.fit.map(self.view.project(mesh.vertices[v].point)))
            .collect();
        c.polygon(&pts, Some(HIGHLIGHT), Some(Stroke::solid(HIGHLIGHT, 0.2)));
    }
}

/// Rows in a panel cell's data column.
const DATA_ROWS: usize = 7;
/// Line pitch of the data rows at the largest text size (2.4 mm), mm.
const DATA_LINE_MM: f64 = 3.0;

/// Text size of the data rows in a cell of `cell`, mm.
fn data_size(cell: DVec2) -> f64 {
    (cell.x * 0.3 / 18.0).clamp(1.6, 2.4)
}

/// The locator box below the data rows of a cell, if it is big enough to read.
fn locator_room(cell: DVec2) -> Option<DVec2> {
    let below = cell.y - 6.0 - DATA_ROWS as f64 * DATA_LINE_MM * data_size(cell) / 2.4;
    let room = DVec2::new(cell.x * 0.30 - 3.0, (below - 3.0).min(cell.x * 0.3));
    (room.x > 5.0 && room.y > 5.0).then_some(room)
}

fn panel_grid(input: &AssemblyInput) -> [usize; 2] {
    let grids = match input.title.page {
        crate::export::PageSize::A3 => PANEL_GRIDS_A3,
        crate::export::PageSize::A4 => PANEL_GRIDS_A4,
    };
    let n = input.plates.plates.len();
    grids
        .iter()
        .rev()
        .find(|(min, _)| n > *min)
        .map_or(grids[0].1, |g| g.1)
}

/// What every panel cell shares: the grid of a panel page and the locator.
#[derive(Debug)]
struct Cells {
    /// Cells across and down a page.
    cols: usize,
    rows: usize,
    /// Cell size, mm.
    size: DVec2,
    /// The drawing box inside a cell: the left 70 %, below the label line.
    draw_room: DVec2,
    /// Material density, kg/m³.
    density: f64,
    /// The locator, when the cells have room for one.
    locator: Option<Locator>,
}

impl Cells {
    fn new(input: &AssemblyInput, frame: &Frame) -> Self {
        let plates = input.plates;
        let [cols, rows] = panel_grid(input);
        let size = DVec2::new(frame.room.x / cols as f64, frame.room.y / rows as f64);
        let density = if plates.summary.volume_m3 > 0.0 {
            plates.summary.mass_kg / plates.summary.volume_m3
        } else {
            0.0
        };
        Cells {
            cols,
            rows,
            size,
            draw_room: DVec2::new(size.x * 0.70, size.y - 8.0)
                - DVec2::splat(2.0 * EDGE_TEXT_ROOM_MM),
            density,
            locator: locator_room(size).map(|room| Locator::new(plates, room)),
        }
    }

    fn per_page(&self) -> usize {
        self.cols * self.rows
    }
}

/// The `page`-th page of panel drawings.
fn panel_page(input: &AssemblyInput, frame: &Frame, cells: &Cells, page: usize) -> PageDraft {
    let plates = input.plates;
    let count = plates.plates.len();
    let first = (page * cells.per_page()).min(count);
    let last = (first + cells.per_page()).min(count);
    // One scale per page, the largest at which its biggest panel fits: a long boundary panel
    // does not shrink every other drawing.
    let extent = plates.plates[first..last]
        .iter()
        .filter_map(|p| bounds(p.outline.iter().chain(&p.inner_outline).copied()))
        .map(|(lo, hi)| hi - lo)
        .fold(DVec2::ZERO, DVec2::max);
    let n = fit_scale(extent, cells.draw_room.max(DVec2::ONE));
    let mut c = Canvas::default();
    for (k, id) in (first..last).enumerate() {
        let (col, row) = (k % cells.cols, k / cells.cols);
        let at = frame.at
            + DVec2::new(
                col as f64 * cells.size.x,
                (cells.rows - 1 - row) as f64 * cells.size.y,
            );
        panel_cell(&mut c, input, cells, id, at, n);
    }
    PageDraft {
        canvas: c,
        title: format!(
            "Panels {} to {}",
            panel_label(first),
            panel_label(last.saturating_sub(1))
        ),
        scale: scale_text(n),
    }
}

/// One panel's drawing and data in the cell with its lower-left corner at `at`, at scale 1:n.
fn panel_cell(c: &mut Canvas, input: &AssemblyInput, cells: &Cells, id: usize, at: DVec2, n: f64) {
    let plates = input.plates;
    let (cell, density) = (cells.size, cells.density);
    let plate = &plates.plates[id];
    let panel = &plates.mesh.panels[id];
    c.rect(at, cell, None, Some(Stroke::solid(GREY, 0.15)));
    let label = panel_label(id);
    c.text(
        at + DVec2::new(2.5, cell.y - 6.0),
        4.0,
        &label,
        Align::Left,
        true,
    );
    // The drawing, outer face seen from outside, centred in the left 70 %.
    let draw_at = at + DVec2::splat(EDGE_TEXT_ROOM_MM);
    let (lo, hi) = bounds(plate.outline.iter().chain(&plate.inner_outline).copied())
        .unwrap_or((DVec2::ZERO, DVec2::ONE));
    let fit = Fit::centred(lo, hi, draw_at, cells.draw_room, n);
    let outer = fit.map_all(&plate.outline);
    let reason = plates.gate.reason(id);
    let fill = if reason.is_some() {
        REJECTED_FILL
    } else {
        FRONT_FILL
    };
    c.polygon(&outer, Some(fill), Some(Stroke::solid(BLACK, 0.35)));
    if let Some(reason) = reason {
        // Two lines under the label, clear of the data column.
        let line = at + DVec2::new(2.5, cell.y - 10.5);
        let heading = "UNBUILDABLE: not nested, not cut";
        c.text_in(
            HIGHLIGHT,
            line,
            REJECTED_TEXT_MM,
            heading,
            Align::Left,
            true,
        );
        let why = line - DVec2::new(0.0, REJECTED_TEXT_MM * 1.4);
        c.text_in(
            HIGHLIGHT,
            why,
            REJECTED_TEXT_MM,
            &reason.to_string(),
            Align::Left,
            false,
        );
    }
    if plate.inner_outline != plate.outline {
        c.polygon(
            &fit.map_all(&plate.inner_outline),
            None,
            Some(Stroke::dashed(BLACK, 0.2, 1.5, 1.0)),
        );
    }
    let k = outer.len();
    for i in 0..k {
        let (a, b) = (outer[i], outer[(i + 1) % k]);
        let d = b - a;
        if d.length() < 1e-9 {
            continue;
        }
        let out = DVec2::new(d.y, -d.x).normalize();
        let mid = (a + b) * 0.5;
        let length = plate.outline[(i + 1) % k].distance(plate.outline[i]);
        let lift = DVec2::new(0.0, EDGE_TEXT_MM * 0.35);
        c.text(
            mid + out * 2.6 - lift,
            EDGE_TEXT_MM,
            &fixed(length, 0),
            Align::Centre,
            false,
        );
        let nb = panel
            .neighbours
            .get(i)
            .copied()
            .flatten()
            .map_or("cut".to_string(), panel_label);
        let bevel = plate.bevels.get(i).copied().unwrap_or(0.0);
        let inside = format!("{nb} {}°", signed(bevel, 1));
        let shift = (text_width(&inside, EDGE_TEXT_MM) * 0.5 * out.x.abs()).max(2.8);
        c.text(
            mid - out * shift - lift,
            EDGE_TEXT_MM,
            &inside,
            Align::Centre,
            false,
        );
    }
    // Data and locator in the right 30 %.
    let col = at + DVec2::new(cell.x * 0.70 + 1.0, 0.0);
    let sheet = input
        .layout
        .and_then(|l| l.placements.get(id).copied().flatten())
        .map_or("-".to_string(), |p| sheet_label(p.sheet));
    let max_bevel = plate.bevels.iter().fold(0.0_f64, |m, b| m.max(b.abs()));
    // An unbuildable plate's area and mass mean nothing (a folded face has a negative one).
    let priced = |figure: String| {
        if reason.is_some() {
            "-".to_string()
        } else {
            figure
        }
    };
    let rows: [(&str, String); DATA_ROWS] = [
        ("Panel", label.clone()),
        // The seed id is what [[ornament.adjust]] takes.
        ("Seed", panel.seed.to_string()),
        ("Sheet", sheet),
        ("Area", priced(fixed(plate.area_outer * 1e-6, 3) + " m²")),
        (
            "Mass",
            priced(fixed(plate.volume * 1e-9 * density, 1) + " kg"),
        ),
        ("Thickness", fixed(plates.thickness, 0) + " mm"),
        ("Max bevel", fixed(max_bevel, 1) + "°"),
    ];
    let size = data_size(cell);
    let row_y = |k: usize| at.y + cell.y - 6.0 - k as f64 * DATA_LINE_MM * size / 2.4;
    // The keys, then the values: two font changes per panel instead of two per row.
    for (k, (key, _)) in rows.iter().enumerate() {
        c.text(DVec2::new(col.x, row_y(k)), size, key, Align::Left, false);
    }
    for (k, (_, value)) in rows.iter().enumerate() {
        let at = DVec2::new(at.x + cell.x - 1.5, row_y(k));
        c.text(at, size, value, Align::Right, true);
    }
    if let Some(l) = &cells.locator {
        l.draw(c, plates, id, DVec2::new(col.x, at.y + 2.0));
    }
}

/// `x` with `decimals` decimals and its sign, `+` for zero too: `+0.1`, `-2.5`, `+0.0`.
fn signed(x: f64, decimals: usize) -> String {
    let digits = fixed(x, decimals);
    if digits.starts_with('-') {
        digits
    } else {
        "+".to_string() + &digits
    }
}

/// The parts of a sheet layout through `fit`, filled and outlined (the inner face dashed), then
/// their labels: after every part, so that no part is drawn over a neighbour's label.
fn draw_sheet_parts(c: &mut Canvas, parts: &[DrawnPart], fit: &Fit) {
    let drawn: Vec<Vec<DVec2>> = parts.iter().map(|p| fit.map_all(&p.polygon)).collect();
    for (part, pts) in parts.iter().zip(&drawn) {
        c.polygon(pts, Some(FRONT_FILL), Some(Stroke::solid(BLACK, 0.25)));
        if let Some(inner) = &part.inner {
            c.polygon(
                &fit.map_all(inner),
                None,
                Some(Stroke::dashed(BLACK, 0.15, 1.2, 0.8)),
            );
        }
    }
    for (part, pts) in parts.iter().zip(&drawn) {
        if let Some((at, size)) = sheet_label_place(pts, &part.label) {
            c.text(at, size, &part.label, Align::Centre, true);
        }
    }
}

/// Where a part's label goes on a sheet layout (page mm): its baseline's centre and its size.
/// It is centred on the point deepest inside the part, as the cut files' labels are (those
/// of the outer face), and as large as fits in the largest circle there (a label at the
/// centroid of a bow-tie panel would lie across its waist and out over its neighbours), but
/// never smaller than SHEET_LABEL_MIN_MM nor larger than SHEET_LABEL_MAX_MM. `None` for a
/// degenerate outline.
fn sheet_label_place(part: &[DVec2], label: &str) -> Option<(DVec2, f64)> {
    let (centre, clearance) = deepest_point(part)?;
    // The label's box, w = text width × size by h = size, within the circle of radius
    // SHEET_LABEL_FILL × clearance: (w/2)² + (h/2)² ≤ r².
    let width = text_width(label, 1.0);
    let fitted = 2.0 * SHEET_LABEL_FILL * clearance / (width * width + 1.0).sqrt();
    let size = fitted.clamp(SHEET_LABEL_MIN_MM, SHEET_LABEL_MAX_MM);
    // Helvetica's capitals are about 0.7 em tall: the baseline 0.35 em below the centre.
    Some((centre - DVec2::new(0.0, 0.35 * size), size))
}

fn sheet_page(layout: &Layout, index: usize, s: &SheetDrawing, frame: &Frame) -> PageDraft {
    let mut c = Canvas::default();
    let use_ = &layout.sheets[index];
    let (lo, hi) = bounds(s.stock.outline.iter().copied()).unwrap_or((DVec2::ZERO, DVec2::ONE));
    let room = DVec2::new(frame.room.x, frame.room.y - 10.0);
    let n = fit_scale(hi - lo, room);
    let fit = Fit::centred(lo, hi, frame.at, room, n);
    c.polygon(
        &fit.map_all(&s.stock.outline),
        Some([0.97, 0.97, 0.95]),
        Some(Stroke::solid(BLACK, 0.35)),
    );
    if let Some(u) = &s.stock.usable {
        c.polygon(
            &fit.map_all(u),
            None,
            Some(Stroke::dashed(GREY, 0.15, 2.0, 1.5)),
        );
    }
    draw_sheet_parts(&mut c, &s.parts, &fit);
    let label = sheet_label(index);
    let caption = format!(
        "{label}: {} ({:.0} × {:.0} mm), {} panels, utilization {:.1} %",
        s.name,
        use_.length_mm,
        use_.width_mm,
        s.parts.len(),
        100.0 * use_.utilization
    );
    c.text(
        frame.at + DVec2::new(3.0, room.y + 3.0),
        4.0,
        &caption,
        Align::Left,
        true,
    );
    PageDraft {
        canvas: c,
        title: format!("Sheet {label}, {}", s.name),
        scale: scale_text(n),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::contains_even_odd;

    /// An hourglass 40 wide and 30 tall, 8 wide at its waist, where its centroid lies.
    fn hourglass() -> Vec<DVec2> {
        [
            (0., 0.),
            (40., 0.),
            (24., 15.),
            (40., 30.),
            (0., 30.),
            (16., 15.),
        ]
        .map(|(x, y)| DVec2::new(x, y))
        .to_vec()
    }

    #[test]
    fn a_sheet_label_lies_inside_its_part_away_from_the_waist() {
        let part = hourglass();
        let label = "P-0001";
        let (at, size) = sheet_label_place(&part, label).expect("a label place");
        assert!(
            size > SHEET_LABEL_MIN_MM && size <= SHEET_LABEL_MAX_MM,
            "{size}"
        );
        // The label's box: its baseline centre `at`, one size tall from 0.35 size below the
        // centre.
        let half = DVec2::new(text_width(label, size) / 2.0, size / 2.0);
        let centre = at + DVec2::new(0.0, 0.35 * size);
        let (lo, hi) = (centre - half, centre + half);
        // In a wing: at the waist it would fit only half as large.
        assert!((centre.y - 15.0).abs() > 5.0, "{centre}");
        for corner in [lo, hi, DVec2::new(lo.x, hi.y), DVec2::new(hi.x, lo.y)] {
            assert!(
                contains_even_odd(&part, corner),
                "{corner} outside the part"
            );
        }
        assert!(
            part.iter()
                .all(|p| !(p.cmpgt(lo).all() && p.cmplt(hi).all())),
            "a corner of the part pokes into the label"
        );
    }

    #[test]
    fn a_sheet_label_keeps_between_its_least_and_largest_size() {
        let tiny: Vec<DVec2> = hourglass().iter().map(|&p| p * 0.05).collect();
        let (_, size) = sheet_label_place(&tiny, "P-0001").expect("a label place");
        assert_eq!(size, SHEET_LABEL_MIN_MM);
        let huge: Vec<DVec2> = hourglass().iter().map(|&p| p * 100.0).collect();
        let (_, size) = sheet_label_place(&huge, "P-0001").expect("a label place");
        assert_eq!(size, SHEET_LABEL_MAX_MM);
        assert!(sheet_label_place(&[DVec2::ZERO, DVec2::X, DVec2::X * 2.0], "P-0001").is_none());
    }

    #[test]
    fn every_part_of_a_sheet_is_drawn_before_any_label() {
        let part = |dx: f64| DrawnPart {
            label: "P-0001".into(),
            polygon: hourglass()
                .iter()
                .map(|&p| p + DVec2::new(dx, 0.0))
                .collect(),
            inner: None,
        };
        let mut c = Canvas::default();
        let fit = Fit::exact(
            DVec2::ZERO,
            DVec2::new(120.0, 30.0),
            DVec2::ZERO,
            DVec2::new(120.0, 30.0),
        );
        draw_sheet_parts(&mut c, &[part(0.0), part(40.0), part(80.0)], &fit);
        let content = String::from_utf8(c.into_content()).expect("ASCII operators");
        let ops: Vec<&str> = content
            .lines()
            .filter_map(|l| l.split(' ').next_back())
            .collect();
        let fills = ops.iter().filter(|&&op| op == "b").count();
        let last_fill = ops.iter().rposition(|&op| op == "b");
        let first_text = ops.iter().position(|&op| op == "BT");
        assert_eq!(fills, 3);
        assert!(last_fill < first_text, "{content}");
    }
}
