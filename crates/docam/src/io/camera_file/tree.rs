//! A small reader of the YAML subset that camera files use, and of JSON (which YAML 1.2 contains
//! in its flow style), into a tree of mappings, sequences and scalars with the line of each node.
//!
//! Read: block mappings and sequences by indentation (spaces), `key: value` with plain, single-
//! or double-quoted keys and scalars, multi-line plain scalars (folded with a space), flow
//! sequences `[...]` and flow mappings `{...}` over any number of lines, tags (`!!opencv-matrix`,
//! kept on the node), `#` comments, the `%YAML:1.0` (OpenCV) or `%YAML 1.2` directive and the
//! `---` document marker. Refused with the line and the problem: tabs in indentation, block
//! scalars (`|`, `>`), anchors and aliases, duplicate keys, a second document, unclosed brackets
//! and quotes, nesting deeper than [`MAX_DEPTH`]. Scalars stay text; the caller decides what
//! they mean. Work is linear in the size of the text.

use std::fmt;

/// The deepest nesting of mappings and sequences read (camera files need 3); deeper text is
/// refused rather than recursed into.
const MAX_DEPTH: usize = 32;

/// A node of the tree: its value, its tag (without the `!`s, e.g. `opencv-matrix`) and the
/// 1-based line where it starts (`None` for nodes not read from text).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Node {
    pub value: Value,
    pub tag: Option<String>,
    pub line: usize,
}

/// What a node holds.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Value {
    /// An empty value (`key:` with nothing under it).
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

impl fmt::Display for SyntaxError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: {}", self.line, self.problem)
    }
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

/// One line of content: 1-based number, indentation (spaces) and the text without the
/// indentation, the comment and trailing blanks.
#[derive(Debug, Clone, Copy)]
struct Line<'a> {
    number: usize,
    indent: usize,
    text: &'a str,
}

/// The text of a line without its comment: `#` at the start or after a blank, outside quotes.
/// A quote opens a quoted scalar only where a scalar can start (the line start, after `:`, `[`,
/// `{`, `,`, or after `- `), so an apostrophe inside a plain word is just a character.
fn strip_comment(text: &str, number: usize) -> Result<&str, SyntaxError> {
    let mut quote: Option<char> = None;
    let mut previous: Option<char> = None; // last non-blank character outside quotes
    let mut after_blank = true;
    let mut escaped = false;
    for (i, c) in text.char_indices() {
        if let Some(q) = quote {
            if escaped {
                escaped = false;
            } else if q == '"' && c == '\\' {
                escaped = true;
            } else if c == q {
                quote = None;
                previous = Some(c);
                after_blank = false;
            }
            continue;
        }
        match c {
            '#' if after_blank => return Ok(text[..i].trim_end()),
            ' ' | '\t' => {
                after_blank = true;
                continue;
            }
            '"' | '\'' if opens_scalar(previous, after_blank) => quote = Some(c),
            _ => previous = Some(c),
        }
        after_blank = false;
    }
    if quote.is_some() {
        return error(
            number,
            "unclosed quote (a quoted scalar must end on its line)",
        );
    }
    Ok(text.trim_end())
}

/// Whether a scalar can start after `previous` (the last non-blank character).
fn opens_scalar(previous: Option<char>, after_blank: bool) -> bool {
    match previous {
        None | Some(':' | '[' | '{' | ',') => true,
        Some('-') => after_blank,
        _ => false,
    }
}

/// The content lines of `text`: directives, document markers, blank and comment lines left out.
fn content_lines(text: &str) -> Result<Vec<Line<'_>>, SyntaxError> {
    let mut lines = Vec::new();
    let mut in_document = false;
    for (index, raw) in text.lines().enumerate() {
        let number = index + 1;
        let raw = if index == 0 {
            raw.trim_start_matches('\u{feff}')
        } else {
            raw
        };
        let body = raw.trim_start_matches(' ');
        let indent = raw.len() - body.len();
        if body.starts_with('\t') {
            return error(
                number,
                "a tab in the indentation (YAML indents with spaces)",
            );
        }
        let text = strip_comment(body, number)?;
        if text.is_empty() {
            continue;
        }
        if indent == 0 && text.starts_with('%') {
            if in_document || !lines.is_empty() {
                return error(number, "a directive inside the document");
            }
            continue;
        }
        if indent == 0 && (text == "---" || text.starts_with("--- ")) {
            if in_document || !lines.is_empty() {
                return error(number, "a second document (a camera file holds one)");
            }
            in_document = true;
            let rest = text[3..].trim_start();
            if !rest.is_empty() {
                return error(number, "content on the `---` line is not supported");
            }
            continue;
        }
        if indent == 0 && text == "..." {
            break;
        }
        lines.push(Line {
            number,
            indent,
            text,
        });
    }
    Ok(lines)
}

/// Reads `text` into a tree. An empty document is [`Value::Null`] at line 1.
pub(crate) fn parse(text: &str) -> Result<Node, SyntaxError> {
    let lines = content_lines(text)?;
    let Some(first) = lines.first().copied() else {
        return Ok(Node {
            value: Value::Null,
            tag: None,
            line: 1,
        });
    };
    let mut parser = Parser {
        lines,
        pos: 0,
        depth: 0,
    };
    let node = if is_flow_start(first.text) {
        parser.pos = 1;
        parser.value_after(first.text, first.number, None)?
    } else {
        parser.block(first.indent)?
    };
    if let Some(extra) = parser.lines.get(parser.pos) {
        return error(
            extra.number,
            "unexpected indentation or content after the document",
        );
    }
    Ok(node)
}

fn is_flow_start(text: &str) -> bool {
    text.starts_with('[') || text.starts_with('{')
}

/// Whether a line is a sequence entry `- ...` (or a bare `-`).
fn is_seq_entry(text: &str) -> bool {
    text == "-" || text.starts_with("- ")
}

/// Whether a line is a `key: value` entry.
fn looks_like_entry(text: &str) -> bool {
    split_entry(text).is_some()
}

/// Splits `key: rest` at the first `:` followed by a blank or the end of the line, outside a
/// quoted key. Returns the key (unquoted) and the rest (trimmed), or `None` if there is no such
/// colon.
fn split_entry(text: &str) -> Option<(String, &str)> {
    if let Some(q @ ('"' | '\'')) = text.chars().next() {
        let (key, used) = quoted(text, q).ok()?;
        let rest = text[used..].trim_start();
        let rest = rest.strip_prefix(':')?;
        if !rest.is_empty() && !rest.starts_with(' ') {
            return None;
        }
        return Some((key, rest.trim()));
    }
    if is_flow_start(text) {
        return None;
    }
    let bytes = text.as_bytes();
    for (i, &b) in bytes.iter().enumerate() {
        if b == b':' && bytes.get(i + 1).is_none_or(|&n| n == b' ') {
            let key = text[..i].trim_end();
            if key.is_empty() {
                return None;
            }
            return Some((key.to_owned(), text[i + 1..].trim()));
        }
    }
    None
}

/// Reads the quoted scalar at the start of `text` (quote `q`), returning its value and the
/// number of bytes it used.
fn quoted(text: &str, q: char) -> Result<(String, usize), String> {
    let mut out = String::new();
    let mut chars = text.char_indices().skip(1).peekable();
    while let Some((i, c)) = chars.next() {
        if c == q {
            if q == '\'' && chars.peek().is_some_and(|&(_, n)| n == '\'') {
                chars.next();
                out.push('\'');
                continue;
            }
            return Ok((out, i + c.len_utf8()));
        }
        if q == '"' && c == '\\' {
            let Some((_, e)) = chars.next() else { break };
            match e {
                'n' => out.push('\n'),
                't' => out.push('\t'),
                'r' => out.push('\r'),
                '0' => out.push('\0'),
                '"' | '\\' | '/' => out.push(e),
                'u' => {
                    let hex: String = (0..4)
                        .filter_map(|_| chars.next().map(|(_, h)| h))
                        .collect();
                    let code = u32::from_str_radix(&hex, 16)
                        .map_err(|_| format!("bad escape \\u{hex}"))?;
                    out.push(char::from_u32(code).unwrap_or('\u{fffd}'));
                }
                other => return Err(format!("unknown escape \\{other}")),
            }
            continue;
        }
        out.push(c);
    }
    Err("unclosed quote".to_owned())
}

struct Parser<'a> {
    lines: Vec<Line<'a>>,
    pos: usize,
    /// How many block nodes enclose the one being read.
    depth: usize,
}

impl Parser<'_> {
    /// The block node whose first line (at `pos`) has indentation `indent`.
    fn block(&mut self, indent: usize) -> Result<Node, SyntaxError> {
        let Some(first) = self.lines.get(self.pos).copied() else {
            return Ok(Node {
                value: Value::Null,
                tag: None,
                line: 1,
            });
        };
        if self.depth >= MAX_DEPTH {
            return error(
                first.number,
                format!("nesting deeper than {MAX_DEPTH} levels"),
            );
        }
        self.depth += 1;
        let node = if is_seq_entry(first.text) {
            self.sequence(indent)
        } else {
            self.mapping(indent)
        };
        self.depth -= 1;
        node
    }

    fn mapping(&mut self, indent: usize) -> Result<Node, SyntaxError> {
        let start = self.lines.get(self.pos).map_or(1, |l| l.number);
        let mut entries: Vec<(String, Node)> = Vec::new();
        while let Some(line) = self.lines.get(self.pos).copied() {
            if line.indent < indent {
                break;
            }
            if line.indent > indent {
                return error(line.number, "unexpected indentation");
            }
            if is_seq_entry(line.text) {
                return error(
                    line.number,
                    "a sequence entry `- ` among the keys of a mapping",
                );
            }
            let Some((key, rest)) = split_entry(line.text) else {
                return error(
                    line.number,
                    format!("expected `key: value`, found `{}`", line.text),
                );
            };
            if entries.iter().any(|(k, _)| *k == key) {
                return error(line.number, format!("duplicate key `{key}`"));
            }
            self.pos += 1;
            let value = self.value_after(rest, line.number, Some((indent, true)))?;
            entries.push((key, value));
        }
        Ok(Node {
            value: Value::Map(entries),
            tag: None,
            line: start,
        })
    }

    fn sequence(&mut self, indent: usize) -> Result<Node, SyntaxError> {
        let start = self.lines.get(self.pos).map_or(1, |l| l.number);
        let mut items = Vec::new();
        while let Some(line) = self.lines.get(self.pos).copied() {
            if line.indent < indent {
                break;
            }
            if line.indent > indent {
                return error(line.number, "unexpected indentation");
            }
            if !is_seq_entry(line.text) {
                break; // a key of the enclosing mapping at the same indentation
            }
            let rest = line.text[1..].trim_start();
            if !rest.is_empty() && looks_like_entry(rest) && !rest.starts_with('!') {
                // `- key: value`: a mapping whose keys are indented to where `key` starts.
                let offset = line.text.len() - rest.len();
                if let Some(slot) = self.lines.get_mut(self.pos) {
                    *slot = Line {
                        number: line.number,
                        indent: indent + offset,
                        text: rest,
                    };
                }
                items.push(self.block(indent + offset)?);
            } else {
                self.pos += 1;
                items.push(self.value_after(rest, line.number, Some((indent, false)))?);
            }
        }
        Ok(Node {
            value: Value::Seq(items),
            tag: None,
            line: start,
        })
    }

    /// The value written after `key:` or `- ` (`rest`, on line `number`) and on the lines that
    /// continue it. `parent` is the indentation of the entry and whether it is a mapping's
    /// (`None` for the document itself).
    fn value_after(
        &mut self,
        rest: &str,
        number: usize,
        parent: Option<(usize, bool)>,
    ) -> Result<Node, SyntaxError> {
        let (tag, rest) = split_tag(rest);
        if rest.starts_with('&') || rest.starts_with('*') {
            return error(number, "anchors and aliases are not supported");
        }
        if rest.starts_with('|') || rest.starts_with('>') {
            return error(number, "block scalars (`|`, `>`) are not supported");
        }
        let parent_indent = parent.map(|(i, _)| i);
        let node = if rest.is_empty() {
            match self.lines.get(self.pos).copied() {
                Some(next) if parent_indent.is_none_or(|p| next.indent > p) => {
                    if is_flow_start(next.text) {
                        self.pos += 1;
                        self.flow(next.text, next.number)?
                    } else {
                        // A nested block belongs to its key's line.
                        Node {
                            line: number,
                            ..self.block(next.indent)?
                        }
                    }
                }
                // `key:` followed by `- item` at the key's own indentation (compact sequence).
                Some(next)
                    if matches!(parent, Some((p, true)) if next.indent == p)
                        && is_seq_entry(next.text) =>
                {
                    self.sequence(next.indent)?
                }
                _ => Node {
                    value: Value::Null,
                    tag: None,
                    line: number,
                },
            }
        } else if is_flow_start(rest) {
            self.flow(rest, number)?
        } else if let Some(q @ ('"' | '\'')) = rest.chars().next() {
            let (text, used) = quoted(rest, q).map_err(|problem| SyntaxError {
                line: number,
                problem,
            })?;
            if !rest[used..].trim().is_empty() {
                return error(
                    number,
                    format!("unexpected `{}` after a quoted scalar", rest[used..].trim()),
                );
            }
            Node {
                value: Value::Scalar(text),
                tag: None,
                line: number,
            }
        } else {
            let mut text = rest.to_owned();
            // A plain scalar continues on more indented lines (folded with a space).
            while let Some(next) = self.lines.get(self.pos).copied() {
                if parent_indent.is_none_or(|p| next.indent <= p) {
                    break;
                }
                if looks_like_entry(next.text) || is_seq_entry(next.text) {
                    return error(
                        next.number,
                        "unexpected indentation (a key or entry under a value)",
                    );
                }
                text.push(' ');
                text.push_str(next.text);
                self.pos += 1;
            }
            Node {
                value: Value::Scalar(text),
                tag: None,
                line: number,
            }
        };
        Ok(Node {
            tag: tag.or(node.tag),
            ..node
        })
    }

    /// A flow node starting with `first` (on line `number`), continued on the following lines
    /// until its brackets close.
    fn flow(&mut self, first: &str, number: usize) -> Result<Node, SyntaxError> {
        let mut text = first.to_owned();
        let mut starts = vec![(0usize, number)]; // byte offset in `text` → line number
        let stray = |line: usize| error(line, "a closing bracket without an opening one");
        let mut depth = bracket_depth(first, 0).or_else(|()| stray(number))?;
        while depth > 0 {
            let Some(next) = self.lines.get(self.pos).copied() else {
                return error(
                    number,
                    "unclosed bracket: the file ends before it is closed",
                );
            };
            depth = bracket_depth(next.text, depth).or_else(|()| stray(next.number))?;
            text.push('\n');
            starts.push((text.len(), next.number));
            text.push_str(next.text);
            self.pos += 1;
        }
        let mut flow = Flow {
            text: &text,
            at: 0,
            starts: &starts,
            depth: self.depth,
        };
        let node = flow.value()?;
        flow.skip_blanks();
        if flow.at < text.len() {
            return error(
                flow.line(),
                format!(
                    "unexpected `{}` after the closing bracket",
                    text[flow.at..].trim()
                ),
            );
        }
        Ok(node)
    }
}

/// Splits a leading tag (`!!opencv-matrix`, `!foo`) off a value.
fn split_tag(rest: &str) -> (Option<String>, &str) {
    if !rest.starts_with('!') {
        return (None, rest);
    }
    let end = rest.find([' ', '[', '{']).unwrap_or(rest.len());
    let tag = rest[..end].trim_start_matches('!');
    (Some(tag.to_owned()), rest[end..].trim_start())
}

/// The bracket depth after one line of flow text that starts at `depth` (quotes respected: a
/// quoted scalar ends on its line); `Err` at a stray closing bracket.
fn bracket_depth(line: &str, mut depth: usize) -> Result<usize, ()> {
    let mut quote: Option<char> = None;
    let mut escaped = false;
    for c in line.chars() {
        if let Some(q) = quote {
            if escaped {
                escaped = false;
            } else if q == '"' && c == '\\' {
                escaped = true;
            } else if c == q {
                quote = None;
            }
            continue;
        }
        match c {
            '"' | '\'' => quote = Some(c),
            '[' | '{' => depth += 1,
            ']' | '}' => depth = depth.checked_sub(1).ok_or(())?,
            _ => {}
        }
    }
    Ok(depth)
}

fn line_at(starts: &[(usize, usize)], offset: usize) -> usize {
    starts
        .iter()
        .take_while(|(s, _)| *s <= offset)
        .last()
        .map_or(1, |&(_, n)| n)
}

/// A reader of one flow node (JSON included).
struct Flow<'a> {
    text: &'a str,
    at: usize,
    starts: &'a [(usize, usize)],
    /// How many nodes enclose the one being read.
    depth: usize,
}

impl Flow<'_> {
    fn line(&self) -> usize {
        line_at(self.starts, self.at)
    }

    fn peek(&self) -> Option<char> {
        self.text[self.at..].chars().next()
    }

    fn skip_blanks(&mut self) {
        while let Some(c) = self.peek() {
            if !c.is_whitespace() {
                break;
            }
            self.at += c.len_utf8();
        }
    }

    fn value(&mut self) -> Result<Node, SyntaxError> {
        self.skip_blanks();
        let line = self.line();
        let tag = if self.peek() == Some('!') {
            let rest = &self.text[self.at..];
            let end = rest
                .find(|c: char| c.is_whitespace() || "[{,]}".contains(c))
                .unwrap_or(rest.len());
            let tag = rest[..end].trim_start_matches('!').to_owned();
            self.at += end;
            self.skip_blanks();
            Some(tag)
        } else {
            None
        };
        if matches!(self.peek(), Some('[' | '{')) {
            if self.depth >= MAX_DEPTH {
                return error(line, format!("nesting deeper than {MAX_DEPTH} levels"));
            }
            self.depth += 1;
        }
        let value = match self.peek() {
            Some('[') => {
                self.at += 1;
                let mut items = Vec::new();
                loop {
                    self.skip_blanks();
                    if self.peek() == Some(']') {
                        self.at += 1;
                        break;
                    }
                    items.push(self.value()?);
                    self.skip_blanks();
                    match self.peek() {
                        Some(',') => self.at += 1,
                        Some(']') => {}
                        _ => return error(self.line(), "expected `,` or `]` in a sequence"),
                    }
                }
                Value::Seq(items)
            }
            Some('{') => {
                self.at += 1;
                let mut entries: Vec<(String, Node)> = Vec::new();
                loop {
                    self.skip_blanks();
                    if self.peek() == Some('}') {
                        self.at += 1;
                        break;
                    }
                    let key_line = self.line();
                    let key = match self.scalar(true)? {
                        Value::Scalar(k) => k,
                        _ => return error(key_line, "expected a key"),
                    };
                    self.skip_blanks();
                    if self.peek() != Some(':') {
                        return error(self.line(), format!("expected `:` after the key `{key}`"));
                    }
                    self.at += 1;
                    let value = self.value()?;
                    if entries.iter().any(|(k, _)| *k == key) {
                        return error(key_line, format!("duplicate key `{key}`"));
                    }
                    entries.push((key, value));
                    self.skip_blanks();
                    match self.peek() {
                        Some(',') => self.at += 1,
                        Some('}') => {}
                        _ => return error(self.line(), "expected `,` or `}` in a mapping"),
                    }
                }
                Value::Map(entries)
            }
            _ => {
                return Ok(Node {
                    value: self.scalar(false)?,
                    tag,
                    line,
                });
            }
        };
        self.depth -= 1;
        Ok(Node { value, tag, line })
    }

    /// A quoted or plain scalar in flow context (a plain one ends at `,`, a bracket, or `:`
    /// followed by a blank or bracket, and folds its line breaks). An empty plain scalar is
    /// [`Value::Null`].
    fn scalar(&mut self, key: bool) -> Result<Value, SyntaxError> {
        let rest = &self.text[self.at..];
        if let Some(q @ ('"' | '\'')) = rest.chars().next() {
            let (text, used) = quoted(rest, q).map_err(|problem| SyntaxError {
                line: self.line(),
                problem,
            })?;
            self.at += used;
            return Ok(Value::Scalar(text));
        }
        let bytes = rest.as_bytes();
        let mut end = 0;
        while let Some(&b) = bytes.get(end) {
            let stop = match b {
                b',' | b'[' | b']' | b'{' | b'}' => true,
                b':' => {
                    key || bytes
                        .get(end + 1)
                        .is_none_or(|n| n.is_ascii_whitespace() || b",[]{}".contains(n))
                }
                _ => false,
            };
            if stop {
                break;
            }
            end += 1;
        }
        let text = rest[..end].split_whitespace().collect::<Vec<_>>().join(" ");
        self.at += end;
        Ok(if text.is_empty() {
            Value::Null
        } else {
            Value::Scalar(text)
        })
    }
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
    fn nested_block_mappings_with_tags_and_multi_line_flow_sequences_are_read() {
        let text = "%YAML:1.0\n---\nwidth: 640 # pixels\nm: !!opencv-matrix\n   rows: 3\n   data: [ 1., 0.,\n       2.5e+02, # a comment\n       -3 ]\nname: \"a # b\"\n";
        let tree = parse(text).unwrap();
        assert_eq!(scalar(tree.get("width").unwrap()), "640");
        let m = tree.get("m").unwrap();
        assert_eq!(m.tag.as_deref(), Some("opencv-matrix"));
        assert_eq!(m.line, 4);
        assert_eq!(scalar(m.get("rows").unwrap()), "3");
        assert_eq!(items(m.get("data").unwrap()), ["1.", "0.", "2.5e+02", "-3"]);
        assert_eq!(m.get("data").unwrap().line, 6);
        assert_eq!(scalar(tree.get("name").unwrap()), "a # b");
    }

    #[test]
    fn flow_mappings_and_json_are_read() {
        let tree =
            parse("m: !!opencv-matrix { rows: 1, cols: 2,\n  dt: d, data: [ 1, 2 ] }\n").unwrap();
        let m = tree.get("m").unwrap();
        assert_eq!(m.tag.as_deref(), Some("opencv-matrix"));
        assert_eq!(items(m.get("data").unwrap()), ["1", "2"]);
        let json =
            parse("{\n  \"a\": [[1, 2], [3, 4]],\n  \"b\":\"x\\\"y\",\"c\": -1.5e-3\n}").unwrap();
        assert_eq!(scalar(json.get("b").unwrap()), "x\"y");
        assert_eq!(scalar(json.get("c").unwrap()), "-1.5e-3");
        assert_eq!(json.get("c").unwrap().line, 3);
    }

    #[test]
    fn block_sequences_compact_and_nested_are_read() {
        let tree = parse("a:\n- 1\n- 2\nb:\n  - x: 1\n    y: 2\n  - z\nc: it's fine\n").unwrap();
        assert_eq!(items(tree.get("a").unwrap()), ["1", "2"]);
        let Value::Seq(b) = &tree.get("b").unwrap().value else {
            panic!()
        };
        assert_eq!(scalar(b[0].get("y").unwrap()), "2");
        assert_eq!(scalar(&b[1]), "z");
        assert_eq!(scalar(tree.get("c").unwrap()), "it's fine");
    }

    #[test]
    fn errors_name_the_line_and_the_problem() {
        let cases = [
            ("a: 1\n  b: 2\n", 2, "indentation"),
            ("a: [1, 2\nb: 3\n", 1, "unclosed bracket"),
            ("a: 1\na: 2\n", 2, "duplicate key"),
            ("a: 1\n\tb: 2\n", 2, "tab"),
            ("a: |\n  text\n", 1, "block scalars"),
            ("a: 1\nb\n", 2, "expected `key: value`"),
            ("a: \"open\n", 1, "unclosed quote"),
            ("a: [1, 2]]\n", 1, "closing bracket"),
            ("a: 1\n---\nb: 2\n", 2, "second document"),
            ("a: &x 1\n", 1, "anchors"),
            ("a: [1 2 : 3]\n", 1, "expected"),
        ];
        for (text, line, problem) in cases {
            let e = parse(text).expect_err(text);
            assert_eq!(e.line, line, "{text:?}: {e}");
            assert!(e.problem.contains(problem), "{text:?}: {e}");
        }
    }

    #[test]
    fn deep_nesting_is_refused_not_recursed_into() {
        let deep_flow = format!("a: {}1{}\n", "[".repeat(100_000), "]".repeat(100_000));
        let e = parse(&deep_flow).unwrap_err();
        assert!(e.problem.contains("nesting deeper"), "{e}");
        let deep_block: String = (0..1000)
            .map(|i| format!("{}k{i}:\n", " ".repeat(i)))
            .collect();
        let e = parse(&deep_block).unwrap_err();
        assert!(
            e.problem.contains("nesting deeper") && e.line == MAX_DEPTH + 1,
            "{e}"
        );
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
        fn camera_like_text_with_random_cuts_is_read_or_refused(cut in 0usize..400, insert in "[\\[\\]{}:,\"'# \n-]{0,3}") {
            let base = "%YAML:1.0\n---\nm: !!opencv-matrix\n   rows: 3\n   data: [ 1., 2.,\n      3. ]\nn: {a: [1, {b: \"x\"}], c: 'y'}\n- z\n";
            let at = cut.min(base.len());
            let text = format!("{}{insert}{}", &base[..at], &base[at..]);
            let _ = parse(&text);
        }
    }

    #[test]
    fn an_empty_document_is_null() {
        assert_eq!(parse("# nothing\n\n").unwrap().value, Value::Null);
    }
}
