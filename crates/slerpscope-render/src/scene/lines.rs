//! Where a key path (`curve[2].radius`) is in a scene's text: its line, for error messages.

/// The line of the scene text that holds the key path `key` (`curve[2].radius`,
/// `camera.eye`, `polyline[0].points[7]`); the deepest part of the path that exists.
#[must_use]
pub fn line_of(text: &str, key: &str) -> Option<usize> {
    use toml::de::{DeTable, DeValue};
    let root = DeTable::parse(text).ok()?;
    let mut span: Option<std::ops::Range<usize>> = None;
    let mut cur: Option<&DeValue> = None;
    let mut table: Option<&DeTable> = Some(root.get_ref());
    for part in key.split('.') {
        let (name, idx) = match part.find('[') {
            Some(b) => (&part[..b], &part[b..]),
            None => (part, ""),
        };
        if !name.is_empty() {
            let t = table?;
            let (_, v) = t.iter().find(|(k, _)| k.get_ref().as_ref() == name)?;
            span = Some(v.span());
            cur = Some(v.get_ref());
        }
        for i in idx
            .split(']')
            .filter_map(|s| s.strip_prefix('['))
            .filter_map(|s| s.parse::<usize>().ok())
        {
            match cur {
                Some(DeValue::Array(a)) => match a.get(i) {
                    Some(v) => {
                        span = Some(v.span());
                        cur = Some(v.get_ref());
                    }
                    None => break,
                },
                _ => break,
            }
        }
        table = match cur {
            Some(DeValue::Table(t)) => Some(t),
            _ => None,
        };
    }
    let start = span?.start.min(text.len());
    Some(text[..start].matches('\n').count() + 1)
}

/// `msg` (an error of [`build`](super::build) that starts with a key path, `curve[2].radius: …`) with the
/// line of that key in the scene text at the end: `curve[2].radius: … (line 14)`.
#[must_use]
pub fn with_line(text: &str, msg: &str) -> String {
    let Some((key, _)) = msg.split_once(": ") else {
        return msg.to_string();
    };
    if key.is_empty() || key.contains(' ') {
        return msg.to_string();
    }
    match line_of(text, key) {
        Some(line) => format!("{msg} (line {line})"),
        None => msg.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::{line_of, with_line};

    #[test]
    fn keys_are_found_on_their_lines() {
        let text = "title = \"t\"\n[camera]\neye = [1, 2, 3]\n\n[[curve]]\nspace = \"sphere\"\n[[curve]]\nradius = -1.0\nkeys = [[1, 0, 0],\n  [0, 1, 0]]\n";
        assert_eq!(line_of(text, "camera.eye"), Some(3));
        assert_eq!(line_of(text, "curve[1].radius"), Some(8));
        assert_eq!(line_of(text, "curve[1].keys[1]"), Some(10));
        assert_eq!(line_of(text, "light[0].direction"), None);
        assert_eq!(
            with_line(text, "curve[1].radius: -1 must be positive"),
            "curve[1].radius: -1 must be positive (line 8)"
        );
        assert_eq!(with_line(text, "no key here"), "no key here");
    }
}
