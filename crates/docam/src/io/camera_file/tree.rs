//! Camera-file text as a tree of mappings, sequences and scalars with the line of each node.
//!
//! JSON (text starting with `{`) is read by serde_json, YAML by saphyr-parser (YAML 1.2, safe
//! Rust), with OpenCV FileStorage's two departures from YAML handled on top: its `%YAML:1.0`
//! first line is read past, and its flow style's `key:value` (no blank after the colon) reads
//! as `key: value`. Refused with the line: duplicate keys, aliases, a second document and
//! nesting deeper than [`MAX_DEPTH`]. Scalars stay text; the caller decides what they mean.

use std::borrow::Cow;
use std::fmt;

use saphyr_parser::{Event, Parser, ScalarStyle};
use serde::de::{Deserialize, Deserializer, MapAccess, Visitor};
use serde_json::value::RawValue;

/// The deepest nesting of mappings and sequences read (camera files need 3).
const MAX_DEPTH: usize = 32;

/// A node of the tree: its value, its tag's suffix (e.g. `opencv-matrix`) and its 1-based line
/// (a collection under a key has the key's line).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Node {
    pub value: Value,
    pub tag: Option<String>,
    pub line: usize,
}

/// What a node holds.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Value {
    /// No value: `key:` with nothing, `~`, `null`.
    Null,
    /// A scalar's text, unquoted and unescaped.
    Scalar(String),
    /// A sequence.
    Seq(Vec<Node>),
    /// A mapping, in the file's order (keys are unique).
    Map(Vec<(String, Node)>),
}

impl Node {
    /// The value of `key` when this node is a mapping.
    pub fn get(&self, key: &str) -> Option<&Node> {
        match &self.value {
            Value::Map(entries) => entries.iter().find(|(k, _)| k == key).map(|(_, v)| v),
            _ => None,
        }
    }
}

/// A syntax error: the 1-based line and what is wrong there.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct SyntaxError {
    pub line: usize,
    pub problem: String,
}

fn error<T>(line: usize, problem: impl Into<String>) -> Result<T, SyntaxError> {
    Err(SyntaxError {
        line,
        problem: problem.into(),
    })
}

/// Whether the text opens with a `%YAML` directive (OpenCV writes `%YAML:1.0`).
pub(crate) fn has_yaml_directive(text: &str) -> bool {
    text.trim_start_matches('\u{feff}')
        .trim_start()
        .starts_with("%YAML")
}

/// Reads `text` into a tree. An empty document is [`Value::Null`] at line 1.
pub(crate) fn parse(text: &str) -> Result<Node, SyntaxError> {
    let text = text.trim_start_matches('\u{feff}');
    if text.trim_start().starts_with('{') {
        json(text)
    } else {
        yaml(text)
    }
}

// ------------------------------------------------------------------------------------------
// JSON
// ------------------------------------------------------------------------------------------

/// A JSON object's entries in the file's order, duplicates kept (to be refused with a line).
struct JsonEntries<'a>(Vec<(String, &'a RawValue)>);

impl<'de> Deserialize<'de> for JsonEntries<'de> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Collect;
        impl<'de> Visitor<'de> for Collect {
            type Value = JsonEntries<'de>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a JSON object")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
                let mut entries = Vec::new();
                while let Some(entry) = map.next_entry()? {
                    entries.push(entry);
                }
                Ok(JsonEntries(entries))
            }
        }
        deserializer.deserialize_map(Collect)
    }
}

/// serde_json's message without its position, at its line.
fn json_error(e: &serde_json::Error) -> SyntaxError {
    let message = e.to_string();
    let position = format!(" at line {} column {}", e.line(), e.column());
    SyntaxError {
        line: e.line().max(1),
        problem: match message.strip_suffix(&position) {
            Some(problem) => format!("{problem} (column {})", e.column()),
            None => message,
        },
    }
}

/// Every value is parsed as a [`RawValue`], a slice of the text, so that its offset gives its
/// line and a number keeps its digits.
fn json(text: &str) -> Result<Node, SyntaxError> {
    let raw: &RawValue = serde_json::from_str(text).map_err(|e| json_error(&e))?;
    let line_starts: Vec<usize> = std::iter::once(0)
        .chain(text.match_indices('\n').map(|(i, _)| i + 1))
        .collect();
    let line = |part: &str| {
        let offset = part.as_ptr() as usize - text.as_ptr() as usize;
        line_starts.partition_point(|&start| start <= offset)
    };
    json_node(raw.get(), 0, &line)
}

fn json_node(raw: &str, depth: usize, line: &dyn Fn(&str) -> usize) -> Result<Node, SyntaxError> {
    let at = line(raw);
    if depth >= MAX_DEPTH && raw.starts_with(['[', '{']) {
        return error(at, format!("nesting deeper than {MAX_DEPTH} levels"));
    }
    // The text was parsed whole already; a part reads again without error.
    let reparse = |e: serde_json::Error| SyntaxError {
        line: at,
        problem: e.to_string(),
    };
    let value = match raw.as_bytes().first() {
        Some(b'{') => {
            let JsonEntries(entries) = serde_json::from_str(raw).map_err(reparse)?;
            let mut map: Vec<(String, Node)> = Vec::with_capacity(entries.len());
            for (key, value) in entries {
                if map.iter().any(|(k, _)| *k == key) {
                    return error(line(value.get()), format!("duplicate key `{key}`"));
                }
                let node = json_node(value.get(), depth + 1, line)?;
                map.push((key, node));
            }
            Value::Map(map)
        }
        Some(b'[') => {
            let items: Vec<&RawValue> = serde_json::from_str(raw).map_err(reparse)?;
            let nodes = items.iter().map(|v| json_node(v.get(), depth + 1, line));
            Value::Seq(nodes.collect::<Result<_, _>>()?)
        }
        Some(b'"') => Value::Scalar(serde_json::from_str(raw).map_err(reparse)?),
        _ if raw == "null" => Value::Null,
        _ => Value::Scalar(raw.to_owned()),
    };
    Ok(Node {
        value,
        tag: None,
        line: at,
    })
}

// ------------------------------------------------------------------------------------------
// YAML
// ------------------------------------------------------------------------------------------

/// A collection being read: its entries so far, its tag and its line.
struct Open {
    entries: Entries,
    tag: Option<String>,
    line: usize,
}

/// The entries of a collection being read; a mapping holds the key (and its line) whose value
/// comes next.
enum Entries {
    Seq(Vec<Node>),
    Map(Vec<(String, Node)>, Option<(String, usize)>),
}

fn yaml(text: &str) -> Result<Node, SyntaxError> {
    let (text, unclosed) = opencv_flow(opencv_header(text));
    let mut stack: Vec<Open> = Vec::new();
    let mut root = None;
    let mut documents = 0;
    for event in Parser::new_from_str(&text) {
        let (event, span) = event.map_err(|e| match unclosed {
            Some(line) if e.marker().line() >= line => SyntaxError {
                line,
                problem: "unclosed bracket: the file ends before it is closed".into(),
            },
            _ => SyntaxError {
                line: e.marker().line(),
                problem: e.info().to_owned(),
            },
        })?;
        let line = span.start.line();
        if let Some(Open {
            entries: Entries::Map(entries, key @ None),
            ..
        }) = stack.last_mut()
        {
            match &event {
                Event::Scalar(text, ..) => {
                    if entries.iter().any(|(k, _)| k == text) {
                        return error(line, format!("duplicate key `{text}`"));
                    }
                    *key = Some((text.to_string(), line));
                    continue;
                }
                Event::SequenceStart(..) | Event::MappingStart(..) => {
                    return error(line, "a key must be a single value");
                }
                _ => {}
            }
        }
        let is_seq = matches!(event, Event::SequenceStart(..));
        let node = match event {
            Event::DocumentStart(_) => {
                documents += 1;
                if documents > 1 {
                    return error(line, "a second document (a camera file holds one)");
                }
                continue;
            }
            Event::Alias(_) => return error(line, "aliases are not supported"),
            Event::Scalar(text, style, _, tag) => Node {
                value: if style == ScalarStyle::Plain
                    && matches!(&*text, "" | "~" | "null" | "Null" | "NULL")
                {
                    Value::Null
                } else {
                    Value::Scalar(text.into_owned())
                },
                tag: tag.map(|t| t.suffix.clone()),
                line,
            },
            Event::SequenceStart(_, tag) | Event::MappingStart(_, tag) => {
                if stack.len() >= MAX_DEPTH {
                    return error(line, format!("nesting deeper than {MAX_DEPTH} levels"));
                }
                let line = match stack.last() {
                    Some(Open {
                        entries: Entries::Map(_, Some((_, key_line))),
                        ..
                    }) => *key_line,
                    _ => line,
                };
                let entries = if is_seq {
                    Entries::Seq(Vec::new())
                } else {
                    Entries::Map(Vec::new(), None)
                };
                let tag = tag.map(|t| t.suffix.clone());
                stack.push(Open { entries, tag, line });
                continue;
            }
            Event::SequenceEnd | Event::MappingEnd => {
                let Some(open) = stack.pop() else { continue };
                Node {
                    value: match open.entries {
                        Entries::Seq(items) => Value::Seq(items),
                        Entries::Map(entries, _) => Value::Map(entries),
                    },
                    tag: open.tag,
                    line: open.line,
                }
            }
            Event::StreamStart | Event::StreamEnd | Event::DocumentEnd | Event::Nothing => continue,
        };
        match stack.last_mut() {
            None => root = Some(node),
            Some(Open {
                entries: Entries::Seq(items),
                ..
            }) => items.push(node),
            Some(Open {
                entries: Entries::Map(entries, key),
                ..
            }) => {
                if let Some((k, _)) = key.take() {
                    entries.push((k, node));
                }
            }
        }
    }
    Ok(root.unwrap_or(Node {
        value: Value::Null,
        tag: None,
        line: 1,
    }))
}

/// The text without OpenCV's `%YAML:1.0` first line (not a YAML directive), lines kept.
fn opencv_header(text: &str) -> &str {
    match text.strip_prefix("%YAML:") {
        Some(rest) => &rest[rest.find('\n').unwrap_or(rest.len())..],
        None => text,
    }
}

/// The text with a blank after each `key:` of a flow mapping that has none (OpenCV's flow style
/// writes `{ rows:3, data:[ ... ] }`), and the line of the first bracket still open at the end.
fn opencv_flow(text: &str) -> (Cow<'_, str>, Option<usize>) {
    let bytes = text.as_bytes();
    let mut blanks = Vec::new();
    // Open brackets: whether a mapping, the line, and (for a mapping) whether at a key.
    let mut open: Vec<(bool, usize, bool)> = Vec::new();
    let mut line = 1;
    let mut at = 0;
    while at < bytes.len() {
        if open.is_empty() {
            // Block context: a flow collection starts a line's value, if any.
            let end = text[at..].find('\n').map_or(bytes.len(), |i| at + i);
            match flow_start(&text[at..end]) {
                Some(start) => at += start,
                None => {
                    at = end + 1;
                    line += 1;
                    continue;
                }
            }
        }
        match bytes[at] {
            b'\n' => line += 1,
            b'#' if bytes[at - 1].is_ascii_whitespace() => {
                at += text[at..].find('\n').unwrap_or(text.len() - at);
                continue;
            }
            q @ (b'"' | b'\'')
                if matches!(
                    text[..at].trim_end().bytes().last(),
                    Some(b'[' | b'{' | b',' | b':')
                ) =>
            {
                let mut i = at + 1;
                while i < bytes.len() && bytes[i] != q {
                    if bytes[i] == b'\\' && q == b'"' {
                        i += 1;
                    }
                    i += 1;
                }
                line += text[at..i.min(bytes.len())].matches('\n').count();
                at = i;
            }
            c @ (b'[' | b'{') => open.push((c == b'{', line, true)),
            b']' | b'}' => {
                open.pop();
            }
            b',' => {
                if let Some((true, _, key)) = open.last_mut() {
                    *key = true;
                }
            }
            b':' => {
                if let Some((true, _, key @ true)) = open.last_mut() {
                    *key = false;
                    if bytes.get(at + 1).is_some_and(|c| !c.is_ascii_whitespace()) {
                        blanks.push(at + 1);
                    }
                }
            }
            _ => {}
        }
        at += 1;
        if open.is_empty() {
            // The rest of the line after the collection closes.
            let rest = text[at.min(bytes.len())..].find('\n');
            at = rest.map_or(bytes.len(), |i| at + i + 1);
            line += usize::from(rest.is_some());
        }
    }
    let unclosed = open.first().map(|&(_, line, _)| line);
    if blanks.is_empty() {
        return (Cow::Borrowed(text), unclosed);
    }
    let mut out = String::with_capacity(text.len() + blanks.len());
    let mut from = 0;
    for at in blanks {
        out.push_str(&text[from..at]);
        out.push(' ');
        from = at;
    }
    out.push_str(&text[from..]);
    (Cow::Owned(out), unclosed)
}

/// Where a flow collection starts on a block line: first thing after indentation, `- ` entries,
/// a `key:` and a tag.
fn flow_start(line: &str) -> Option<usize> {
    let mut rest = line.trim_start();
    while let Some(after) = rest.strip_prefix("- ") {
        rest = after.trim_start();
    }
    if !rest.starts_with(['[', '{', '#']) {
        let colon = rest
            .find(": ")
            .or_else(|| rest.ends_with(':').then(|| rest.len() - 1))?;
        rest = rest[colon + 1..].trim_start();
        if rest.starts_with('!') {
            rest = rest[rest.find(' ')?..].trim_start();
        }
    }
    rest.starts_with(['[', '{'])
        .then(|| line.len() - rest.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scalar(node: &Node) -> &str {
        match &node.value {
            Value::Scalar(s) => s,
            other => panic!("not a scalar: {other:?}"),
        }
    }

    fn items(node: &Node) -> Vec<&str> {
        match &node.value {
            Value::Seq(items) => items.iter().map(scalar).collect(),
            other => panic!("not a sequence: {other:?}"),
        }
    }

    #[test]
    fn opencv_yaml_is_read_with_its_tags_lines_and_digits() {
        let text = "%YAML:1.0\n---\nwidth: 640 # pixels\nm: !!opencv-matrix\n   rows: 3\n   data: [ 1., 0.,\n       2.5e+02, # a comment\n       -3 ]\nname: \"a # b\"\nnone:\n";
        let tree = parse(text).unwrap();
        assert_eq!(scalar(tree.get("width").unwrap()), "640");
        let m = tree.get("m").unwrap();
        assert_eq!((m.tag.as_deref(), m.line), (Some("opencv-matrix"), 4));
        assert_eq!(scalar(m.get("rows").unwrap()), "3");
        assert_eq!(items(m.get("data").unwrap()), ["1.", "0.", "2.5e+02", "-3"]);
        assert_eq!(m.get("data").unwrap().line, 6);
        assert_eq!(scalar(tree.get("name").unwrap()), "a # b");
        assert_eq!(tree.get("none").unwrap().value, Value::Null);
    }

    #[test]
    fn opencv_flow_style_key_value_without_a_blank_is_read() {
        let text = "m: !!opencv-matrix { rows:1, cols:2,\n  dt:d, data:[ 1, 2 ] }\nn: {url: http://x, 'k':'v'}\n";
        let tree = parse(text).unwrap();
        let m = tree.get("m").unwrap();
        assert_eq!(m.tag.as_deref(), Some("opencv-matrix"));
        assert_eq!(scalar(m.get("dt").unwrap()), "d");
        assert_eq!(items(m.get("data").unwrap()), ["1", "2"]);
        assert_eq!(m.get("data").unwrap().line, 2);
        let n = tree.get("n").unwrap();
        assert_eq!(scalar(n.get("url").unwrap()), "http://x");
        assert_eq!(scalar(n.get("k").unwrap()), "v");
    }

    #[test]
    fn json_is_read_with_lines_and_the_digits_as_written() {
        let json = parse(
            "{\n  \"a\": [[1, 2], [3, 4]],\n  \"b\":\"x\\\"y\",\"c\": -1.5e-3,\n  \"d\": null\n}",
        )
        .unwrap();
        assert_eq!(scalar(json.get("b").unwrap()), "x\"y");
        assert_eq!(scalar(json.get("c").unwrap()), "-1.5e-3");
        assert_eq!(json.get("c").unwrap().line, 3);
        assert_eq!(json.get("d").unwrap().value, Value::Null);
        let Value::Seq(rows) = &json.get("a").unwrap().value else {
            panic!()
        };
        assert_eq!(items(&rows[1]), ["3", "4"]);
    }

    #[test]
    fn errors_name_the_line_and_the_problem() {
        let cases = [
            ("a: 1\n  b: 2\n", 2, "mapping values"),
            ("a: 1\nb: [1, 2,\n  3\n", 2, "unclosed bracket"),
            ("a: 1\na: 2\n", 2, "duplicate key `a`"),
            ("{\"a\": 1,\n \"a\": 2}", 2, "duplicate key `a`"),
            ("{\"a\": 1,\n \"b\": .5}", 2, "expected value (column 7)"),
            ("a: 1\nb:\n\t- 2\n", 3, "tabs"),
            ("a: 1\n---\nb: 2\n", 2, "second document"),
            ("a: &x 1\nb: *x\n", 2, "aliases"),
            ("? [1]\n: 2\n", 1, "a key must be a single value"),
        ];
        for (text, line, problem) in cases {
            let e = parse(text).expect_err(text);
            assert_eq!(e.line, line, "{text:?}: {e:?}");
            assert!(e.problem.contains(problem), "{text:?}: {e:?}");
        }
    }

    #[test]
    fn deep_nesting_is_refused() {
        for open in ["a: ", "{\"a\": "] {
            let close = if open.starts_with('{') { "}" } else { "" };
            let deep = format!(
                "{open}{}1{}{close}",
                "[".repeat(100_000),
                "]".repeat(100_000)
            );
            let e = parse(&deep).unwrap_err();
            assert!(
                e.problem.contains("nesting") || e.problem.contains("recursion"),
                "{e:?}"
            );
        }
        let deep_block: String = (0..1000)
            .map(|i| format!("{}k{i}:\n", " ".repeat(i)))
            .collect();
        let e = parse(&deep_block).unwrap_err();
        assert!(e.problem.contains("nesting deeper"), "{e:?}");
    }

    #[test]
    fn a_flow_list_over_many_lines_is_read_whole() {
        let lines: Vec<String> = (0..50_000).map(|i| format!("    {i}.5,")).collect();
        let text = format!("data: [\n{}\n    -1 ]\nnext: 2\n", lines.join("\n"));
        let tree = parse(&text).unwrap();
        let Value::Seq(items) = &tree.get("data").unwrap().value else {
            panic!()
        };
        assert_eq!(items.len(), 50_001);
        assert_eq!(scalar(&items[49_999]), "49999.5");
        assert_eq!(scalar(tree.get("next").unwrap()), "2");
    }

    proptest::proptest! {
        #[test]
        fn any_text_is_read_or_refused_without_panicking(text in "(?s)[ -~\n\t\u{e9}]{0,200}") {
            let _ = parse(&text);
        }

        #[test]
        fn camera_like_text_with_random_cuts_is_read_or_refused(cut in 0usize..400, insert in "[\\[\\]{}:,\"'# \n\u{e9}-]{0,3}") {
            let base = "%YAML:1.0\n---\nm: !!opencv-matrix { rows:3, dt:d,\n  data:[ 1., 'é', \"x\\\"\" ] }\nn: {a: [1, {b: \"x\"}], c: 'y'}\nj: [\"é#\", {k:v}]\n";
            let at = (0..=cut.min(base.len())).rev().find(|&i| base.is_char_boundary(i)).unwrap_or(0);
            let text = format!("{}{insert}{}", &base[..at], &base[at..]);
            let _ = parse(&text);
            let _ = parse(&format!("{{{text}"));
        }
    }

    #[test]
    fn an_empty_document_is_null() {
        assert_eq!(parse("# nothing\n\n").unwrap().value, Value::Null);
        assert_eq!(parse("%YAML:1.0\n---\n").unwrap().value, Value::Null);
    }
}
