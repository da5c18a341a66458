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

#[cfg(test)]
mod tests {
    use super::one_line;

    #[test]
    fn control_characters_are_escaped_and_the_rest_kept() {
        assert_eq!(one_line("cannot read map a\nb: no"), "cannot read map a\\nb: no");
        assert_eq!(one_line("tab\there\r\u{7}"), "tab\\there\\r\\u{7}");
        assert_eq!(one_line("plain: ünïcode"), "plain: ünïcode");
        assert!(!one_line("x\n\n\ny").contains('\n'));
    }
}
