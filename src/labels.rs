//! Labels as the site crew reads them: panels `P-0001`, edges `E-0001`, sheets `S-001`.

/// The label of the panel with id `id` (0-based): `P-0001` for id 0.
pub fn panel_label(id: usize) -> String {
    format!("P-{:04}", id + 1)
}

/// `labels[id]`, or the bare id where `labels` has no entry for it.
pub fn label_or_id(labels: &[String], id: usize) -> String {
    labels.get(id).cloned().unwrap_or_else(|| format!("{id}"))
}

/// The label of the edge with id `id` (0-based): `E-0001` for id 0.
pub fn edge_label(id: usize) -> String {
    format!("E-{:04}", id + 1)
}

/// The label of the sheet with index `index` (0-based): `S-001` for index 0.
pub fn sheet_label(index: usize) -> String {
    format!("S-{:03}", index + 1)
}

/// The file stem of the `i`-th used sheet's cut files: `sheet-001` for 0.
pub fn sheet_file_stem(i: usize) -> String {
    format!("sheet-{:03}", i + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_are_one_based_and_padded() {
        assert_eq!(panel_label(0), "P-0001");
        assert_eq!(panel_label(12344), "P-12345");
        assert_eq!(edge_label(9), "E-0010");
        assert_eq!(sheet_label(0), "S-001");
        let labels = [panel_label(0)];
        assert_eq!(label_or_id(&labels, 0), "P-0001");
        assert_eq!(label_or_id(&labels, 7), "7");
    }
}
