//! Messages as one line: every failure the CLI prints, and every exception the Python package
//! raises, is one line, whatever a user's path or value holds.

/// `text` with its control characters escaped (`\n` as the two characters `\` `n`, others as
/// `\u{..}`), so that a message naming a path or value with a line break stays one line.
pub fn one_line(text: &str) -> String {
    if !text.chars().any(char::is_control) {
        return text.to_string();
    }
    text.chars()
        .map(|c| if c.is_control() { c.escape_default().to_string() } else { c.to_string() })
        .collect()
}

/// A quoted excerpt of a user's text for a message: at most `max` characters of it (then
/// `...`), Rust-quoted, so that a 64 KiB line of NUL bytes is not echoed whole.
pub fn excerpt(text: &str, max: usize) -> String {
    let cut: String = text.chars().take(max).collect();
    if cut.len() < text.len() {
        format!("{cut:?}...")
    } else {
        format!("{cut:?}")
    }
}

#[cfg(test)]
mod tests {
    use super::{excerpt, one_line};

    #[test]
    fn an_excerpt_is_short_and_says_it_was_cut() {
        assert_eq!(excerpt("voxel 1 2", 40), "\"voxel 1 2\"");
        let long = "\0".repeat(65536);
        let e = excerpt(&long, 8);
        assert!(e.len() < 60 && e.ends_with("..."), "{e}");
    }

    #[test]
    fn control_characters_are_escaped_and_the_rest_kept() {
        assert_eq!(one_line("cannot read map a\nb: no"), "cannot read map a\\nb: no");
        assert_eq!(one_line("tab\there\r\u{7}"), "tab\\there\\r\\u{7}");
        assert_eq!(one_line("plain: ünïcode"), "plain: ünïcode");
        assert!(!one_line("x\n\n\ny").contains('\n'));
    }
}
