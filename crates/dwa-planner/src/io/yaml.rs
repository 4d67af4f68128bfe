//! The small part of YAML that map_server files use: one `key: value` per line, values that
//! are plain or quoted scalars or one-line flow lists `[a, b, c]`, `#` comments, and `---` /
//! `...` document markers. Anything nested under a key is kept as "not a scalar", so that an
//! unknown key with a block value is ignored and a known key with one is refused by line.

use super::{line_error, FormatError};

/// A value as written.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Value {
    /// A scalar, unquoted (quotes removed, escapes resolved).
    Scalar(String),
    /// A one-line flow list of scalars.
    List(Vec<String>),
    /// A nested block (indented lines or `- ` items under the key): not read here.
    Block,
}

/// One `key: value` entry and the line it starts on.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Entry {
    pub key: String,
    pub value: Value,
    pub line: usize,
}

/// Parses the entries of `text` in order; duplicate keys are refused.
pub(crate) fn parse_entries(text: &str, file: &str) -> Result<Vec<Entry>, FormatError> {
    let mut entries: Vec<Entry> = Vec::new();
    for (index, raw_line) in text.lines().enumerate() {
        let line = index + 1;
        let content = strip_comment(raw_line, file, line)?;
        let trimmed = content.trim_end();
        if trimmed.trim().is_empty() {
            continue;
        }
        let indented = trimmed.starts_with([' ', '\t']);
        if indented || trimmed.starts_with("- ") || trimmed == "-" {
            // A nested line belongs to the previous key's block value.
            match entries.last_mut() {
                Some(entry) if matches!(entry.value, Value::Block) => continue,
                Some(entry) if matches!(&entry.value, Value::Scalar(s) if s.is_empty()) => {
                    entry.value = Value::Block;
                    continue;
                }
                _ => {
                    return Err(line_error(
                        file,
                        line,
                        "unexpected indented line: map files hold one `key: value` per line",
                    ))
                }
            }
        }
        if trimmed == "---" || trimmed == "..." {
            continue;
        }
        let (key, rest) = split_key(trimmed).ok_or_else(|| {
            line_error(
                file,
                line,
                format!("expected `key: value`, found {trimmed:?}"),
            )
        })?;
        if let Some(previous) = entries.iter().find(|e| e.key == key) {
            return Err(line_error(
                file,
                line,
                format!("`{key}` is given twice (first on line {})", previous.line),
            ));
        }
        let value = parse_value(rest.trim(), file, line)?;
        entries.push(Entry {
            key: key.to_string(),
            value,
            line,
        });
    }
    Ok(entries)
}

/// The line without its comment: `#` at the start or after whitespace, outside quotes.
fn strip_comment<'a>(line: &'a str, file: &str, number: usize) -> Result<&'a str, FormatError> {
    let mut quote: Option<char> = None;
    let mut previous: Option<char> = None;
    let mut chars = line.char_indices().peekable();
    while let Some((at, c)) = chars.next() {
        match quote {
            Some('"') if c == '\\' => {
                // Skip the escaped character.
                chars.next();
            }
            Some(q) if c == q => {
                if q == '\'' && chars.peek().map(|&(_, n)| n) == Some('\'') {
                    // '' inside single quotes is one quote.
                    chars.next();
                } else {
                    quote = None;
                }
            }
            Some(_) => {}
            None if c == '#' && previous.is_none_or(char::is_whitespace) => {
                return Ok(&line[..at]);
            }
            None if (c == '"' || c == '\'') && opens_quote(previous) => quote = Some(c),
            None => {}
        }
        previous = Some(c);
    }
    if quote.is_some() {
        return Err(line_error(file, number, "a quoted string is not closed"));
    }
    Ok(line)
}

/// A quote opens a quoted scalar only at the start of a value or list element.
fn opens_quote(previous: Option<char>) -> bool {
    previous.is_none_or(|p| p.is_whitespace() || p == '[' || p == ',' || p == ':')
}

/// Splits `key: rest` at the first `:` followed by a space or the end of the line.
fn split_key(line: &str) -> Option<(&str, &str)> {
    let bytes = line.as_bytes();
    let colon = (0..bytes.len())
        .find(|&i| bytes[i] == b':' && bytes.get(i + 1).is_none_or(|b| b.is_ascii_whitespace()))?;
    let key = line[..colon].trim();
    let key = key
        .strip_prefix('"')
        .and_then(|k| k.strip_suffix('"'))
        .or_else(|| key.strip_prefix('\'').and_then(|k| k.strip_suffix('\'')))
        .unwrap_or(key);
    (!key.is_empty()).then_some((key, &line[colon + 1..]))
}

fn parse_value(text: &str, file: &str, line: usize) -> Result<Value, FormatError> {
    if let Some(inner) = text.strip_prefix('[') {
        let inner = inner.strip_suffix(']').ok_or_else(|| {
            line_error(
                file,
                line,
                "a `[` list must close with `]` on the same line",
            )
        })?;
        if inner.trim().is_empty() {
            return Ok(Value::List(Vec::new()));
        }
        let items = split_list(inner)
            .into_iter()
            .map(|item| parse_scalar(item.trim(), file, line))
            .collect::<Result<Vec<_>, _>>()?;
        return Ok(Value::List(items));
    }
    if text.starts_with('{') || text.starts_with('|') || text.starts_with('>') {
        // Flow maps and block scalars are not used by map_server files.
        return Ok(Value::Block);
    }
    Ok(Value::Scalar(parse_scalar(text, file, line)?))
}

/// Splits list items at commas outside quotes.
fn split_list(inner: &str) -> Vec<&str> {
    let mut items = Vec::new();
    let mut quote: Option<char> = None;
    let mut start = 0;
    for (at, c) in inner.char_indices() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None if c == '"' || c == '\'' => quote = Some(c),
            None if c == ',' => {
                items.push(&inner[start..at]);
                start = at + 1;
            }
            None => {}
        }
    }
    items.push(&inner[start..]);
    items
}

/// A plain or quoted scalar, quotes removed.
fn parse_scalar(text: &str, file: &str, line: usize) -> Result<String, FormatError> {
    if let Some(body) = text.strip_prefix('"') {
        let mut out = String::new();
        let mut chars = body.chars();
        while let Some(c) = chars.next() {
            match c {
                '"' => {
                    return if chars.as_str().trim().is_empty() {
                        Ok(out)
                    } else {
                        Err(line_error(file, line, "text after a closing quote"))
                    }
                }
                '\\' => match chars.next() {
                    Some('n') => out.push('\n'),
                    Some('t') => out.push('\t'),
                    Some('\\') => out.push('\\'),
                    Some('"') => out.push('"'),
                    Some('/') => out.push('/'),
                    Some(other) => {
                        return Err(line_error(
                            file,
                            line,
                            format!("unsupported escape `\\{other}` in a quoted string"),
                        ))
                    }
                    None => break,
                },
                c => out.push(c),
            }
        }
        return Err(line_error(file, line, "a quoted string is not closed"));
    }
    if let Some(body) = text.strip_prefix('\'') {
        let mut out = String::new();
        let mut chars = body.chars().peekable();
        while let Some(c) = chars.next() {
            if c == '\'' {
                if chars.peek() == Some(&'\'') {
                    chars.next();
                    out.push('\'');
                } else {
                    let rest: String = chars.collect();
                    return if rest.trim().is_empty() {
                        Ok(out)
                    } else {
                        Err(line_error(file, line, "text after a closing quote"))
                    };
                }
            } else {
                out.push(c);
            }
        }
        return Err(line_error(file, line, "a quoted string is not closed"));
    }
    Ok(text.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scalar(s: &str) -> Value {
        Value::Scalar(s.to_string())
    }

    #[test]
    fn entries_with_comments_quotes_and_lists() {
        let text = "---\n# header\nimage: \"my map #1.pgm\"  # the image\nresolution: 0.05\n\
                    origin: [-1.5, 2, 0.0]\nname: 'it''s'\nempty: []\n";
        let entries = parse_entries(text, "m.yaml").expect("parses");
        let got: Vec<(&str, &Value, usize)> = entries
            .iter()
            .map(|e| (e.key.as_str(), &e.value, e.line))
            .collect();
        assert_eq!(got.len(), 5, "{got:?}");
        assert_eq!(got[0], ("image", &scalar("my map #1.pgm"), 3));
        assert_eq!(got[1], ("resolution", &scalar("0.05"), 4));
        let list = Value::List(vec!["-1.5".into(), "2".into(), "0.0".into()]);
        assert_eq!(got[2], ("origin", &list, 5));
        assert_eq!(got[3], ("name", &scalar("it's"), 6));
        assert_eq!(got[4], ("empty", &Value::List(Vec::new()), 7));
    }

    #[test]
    fn bad_line_is_named() {
        let error = parse_entries("image: a.pgm\nmode:trinary\n", "m.yaml").unwrap_err();
        assert_eq!(error.line, Some(2));
        let error = parse_entries("a: 1\nb: [1, 2\n", "m.yaml").unwrap_err();
        assert_eq!(error.line, Some(2));
        let error = parse_entries("a: \"open\n", "m.yaml").unwrap_err();
        assert_eq!(error.line, Some(1));
        let error = parse_entries("a: 1\n\nb: 2\na: 3\n", "m.yaml").unwrap_err();
        assert_eq!(error.line, Some(4));
        assert!(error.message.contains("line 1"), "{error}");
    }

    #[test]
    fn nested_blocks_are_kept_as_blocks() {
        let text = "extra:\n  - 1\n  - 2\nother:\n  a: 1\nimage: m.pgm\n";
        let entries = parse_entries(text, "m.yaml").expect("parses");
        assert_eq!(entries[0].value, Value::Block);
        assert_eq!(entries[1].value, Value::Block);
        assert_eq!(entries[2].value, scalar("m.pgm"));
        let error = parse_entries("image: m.pgm\n  stray: 1\n", "m.yaml").unwrap_err();
        assert_eq!(error.line, Some(2));
    }
}
