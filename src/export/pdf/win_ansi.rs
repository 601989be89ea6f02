//! WinAnsiEncoding, the encoding of the builtin PDF fonts: which characters `assembly.pdf` can
//! show and their bytes.

/// The characters of Windows-1252 between 0x80 and 0x9F, by byte: the builtin fonts'
/// WinAnsiEncoding puts typographic punctuation there (`–`, `—`, `…`, `„`, `€`); `None` where
/// the code is unused.
const WIN_ANSI_HIGH: [Option<char>; 32] = [
    Some('€'),
    None,
    Some('‚'),
    Some('ƒ'),
    Some('„'),
    Some('…'),
    Some('†'),
    Some('‡'),
    Some('ˆ'),
    Some('‰'),
    Some('Š'),
    Some('‹'),
    Some('Œ'),
    None,
    Some('Ž'),
    None,
    None,
    Some('‘'),
    Some('’'),
    Some('“'),
    Some('”'),
    Some('•'),
    Some('–'),
    Some('—'),
    Some('˜'),
    Some('™'),
    Some('š'),
    Some('›'),
    Some('œ'),
    None,
    Some('ž'),
    Some('Ÿ'),
];

/// The byte of `c` in WinAnsiEncoding (the builtin Helvetica's), if it has one: printable
/// ASCII, Latin-1, and the typographic characters of Windows-1252.
pub fn win_ansi(c: char) -> Option<u8> {
    match c as u32 {
        code @ (0x20..=0x7E | 0xA0..=0xFF) => u8::try_from(code).ok(),
        _ => WIN_ANSI_HIGH
            .iter()
            .position(|&w| w == Some(c))
            .and_then(|i| u8::try_from(0x80 + i).ok()),
    }
}

/// Whether the builtin Helvetica (WinAnsi encoding) can show `c`.
pub fn pdf_printable(c: char) -> bool {
    win_ansi(c).is_some()
}
