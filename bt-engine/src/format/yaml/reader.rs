//! The YAML document model the hoi-bt/1 reader works on, and a one-pass reader for the part
//! of YAML that tree files use.
//!
//! [`read_common`] reads ASCII text made of block maps and lists, one-line flow maps and lists,
//! plain and simply quoted scalars and comments — what [`super::print`] writes and what people
//! write by hand — in one pass without an event stream or hashed maps. On anything else
//! (anchors, tags, block scalars, multi-line scalars or flow collections, empty values, tabs,
//! non-ASCII text, duplicate keys, malformed input, …) it answers `None` and the caller reads
//! the text with marked-yaml, which also reports every error. Where it answers, its result
//! equals marked-yaml's, positions included (a test compares both on every tree in the repo).

use std::borrow::Cow;

/// Where a YAML node starts: character index (0-based), line and column (1-based), as
/// marked-yaml's `Marker`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Mark {
    pub index: usize,
    pub line: u32,
    pub col: u32,
}

/// A scalar: its text (escapes resolved, quotes removed) and where it starts (at the opening
/// quote when quoted).
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Scalar<'a> {
    pub text: Cow<'a, str>,
    pub mark: Option<Mark>,
}

impl Scalar<'_> {
    pub fn as_str(&self) -> &str {
        &self.text
    }
}

/// A YAML node: a scalar, a map (keys in document order) or a list.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) enum YNode<'a> {
    Scalar(Scalar<'a>),
    Mapping(Vec<(Scalar<'a>, YNode<'a>)>, Option<Mark>),
    Sequence(Vec<YNode<'a>>, Option<Mark>),
}

impl<'a> YNode<'a> {
    pub fn mark(&self) -> Option<Mark> {
        match self {
            YNode::Scalar(s) => s.mark,
            YNode::Mapping(_, m) | YNode::Sequence(_, m) => *m,
        }
    }

    pub fn as_scalar(&self) -> Option<&Scalar<'a>> {
        match self {
            YNode::Scalar(s) => Some(s),
            _ => None,
        }
    }

    pub fn as_mapping(&self) -> Option<&[(Scalar<'a>, YNode<'a>)]> {
        match self {
            YNode::Mapping(m, _) => Some(m),
            _ => None,
        }
    }
}

/// Nodes nested deeper than this are cut off when converting from marked-yaml (the tree
/// reader stops far above it, at `MAX_DEPTH` tree levels).
const CONVERT_DEPTH: usize = 4096;

fn mark_of(m: Option<&marked_yaml::Marker>) -> Option<Mark> {
    m.map(|m| Mark {
        index: m.character(),
        line: m.line() as u32,
        col: m.column() as u32,
    })
}

pub(super) fn scalar_of(s: &marked_yaml::types::MarkedScalarNode) -> Scalar<'static> {
    Scalar {
        text: Cow::Owned(s.as_str().to_string()),
        mark: mark_of(s.span().start()),
    }
}

/// marked-yaml's node as a [`YNode`].
pub(super) fn from_marked(n: &marked_yaml::Node) -> YNode<'static> {
    convert(n, 0)
}

fn convert(n: &marked_yaml::Node, depth: usize) -> YNode<'static> {
    let mark = mark_of(n.span().start());
    match n {
        marked_yaml::Node::Scalar(s) => YNode::Scalar(scalar_of(s)),
        _ if depth >= CONVERT_DEPTH => YNode::Sequence(Vec::new(), mark),
        marked_yaml::Node::Mapping(m) => YNode::Mapping(
            m.iter()
                .map(|(k, v)| (scalar_of(k), convert(v, depth + 1)))
                .collect(),
            mark,
        ),
        marked_yaml::Node::Sequence(s) => {
            YNode::Sequence(s.iter().map(|v| convert(v, depth + 1)).collect(), mark)
        }
    }
}

/// The common-YAML reader's nesting limit; deeper documents go to marked-yaml.
const MAX_NESTING: usize = 1024;
/// Longer keys go to marked-yaml (YAML limits implicit keys to 1024 characters).
const MAX_KEY: usize = 1000;

/// Reads `text` if it only uses common YAML (see the module docs); `None` otherwise.
pub(super) fn read_common(text: &str) -> Option<YNode<'_>> {
    if !text.is_ascii() || text.bytes().any(|b| b == b'\t' || b == b'\r') {
        return None;
    }
    let mut r = Reader {
        text,
        bytes: text.as_bytes(),
        pos: 0,
        line: 1,
        line_start: 0,
        depth: 0,
    };
    let indent = r.next_content_line()?;
    if indent != 0 {
        return None;
    }
    let rest = &r.bytes[r.pos..];
    if rest.starts_with(b"---") || rest.starts_with(b"...") || rest.first() == Some(&b'%') {
        return None;
    }
    // marked-yaml wants a map at the top.
    let root = r.block_mapping(0)?;
    if r.next_content_line().is_some() {
        return None;
    }
    Some(root)
}

struct Reader<'a> {
    text: &'a str,
    bytes: &'a [u8],
    pos: usize,
    line: u32,
    line_start: usize,
    depth: usize,
}

/// Characters that may not start a plain scalar.
fn is_indicator(b: u8) -> bool {
    matches!(
        b,
        b'-' | b'?'
            | b':'
            | b','
            | b'['
            | b']'
            | b'{'
            | b'}'
            | b'#'
            | b'&'
            | b'*'
            | b'!'
            | b'|'
            | b'>'
            | b'\''
            | b'"'
            | b'%'
            | b'@'
            | b'`'
    )
}

fn is_flow_indicator(b: u8) -> bool {
    matches!(b, b',' | b'[' | b']' | b'{' | b'}')
}

impl<'a> Reader<'a> {
    fn peek(&self) -> Option<u8> {
        self.bytes.get(self.pos).copied()
    }

    fn peek_at(&self, ahead: usize) -> Option<u8> {
        self.bytes.get(self.pos + ahead).copied()
    }

    fn mark(&self) -> Mark {
        Mark {
            index: self.pos,
            line: self.line,
            col: (self.pos - self.line_start + 1) as u32,
        }
    }

    fn column(&self) -> usize {
        self.pos - self.line_start
    }

    fn skip_spaces(&mut self) {
        while self.peek() == Some(b' ') {
            self.pos += 1;
        }
    }

    /// At the end of a line's content: spaces, an optional comment, then the line break
    /// (or the end of the text). Moves past the break. `None` if anything else follows.
    fn end_line(&mut self) -> Option<()> {
        self.skip_spaces();
        match self.peek() {
            None => Some(()),
            Some(b'\n') => {
                self.pos += 1;
                self.line += 1;
                self.line_start = self.pos;
                Some(())
            }
            // A comment needs whitespace before it (or the start of the line).
            Some(b'#') if self.pos == self.line_start || self.bytes[self.pos - 1] == b' ' => {
                while !matches!(self.peek(), None | Some(b'\n')) {
                    self.pos += 1;
                }
                self.end_line()
            }
            _ => None,
        }
    }

    /// Skips blank and comment-only lines from the start of a line; stops at the first
    /// content character and answers its indentation, `None` at the end of the text.
    fn next_content_line(&mut self) -> Option<usize> {
        loop {
            self.skip_spaces();
            match self.peek() {
                None => return None,
                Some(b'\n' | b'#') => {
                    self.end_line()?;
                }
                Some(_) => return Some(self.column()),
            }
        }
    }

    /// The indentation of the next content line, staying before it (`None` at the end).
    fn peek_indent(&mut self) -> Option<usize> {
        let (pos, line, start) = (self.pos, self.line, self.line_start);
        let indent = self.next_content_line()?;
        self.pos = pos;
        self.line = line;
        self.line_start = start;
        Some(indent)
    }

    /// Moves to the first content character of the next content line (known to exist).
    fn skip_to_content(&mut self) {
        let _ = self.next_content_line();
    }

    fn enter(&mut self) -> Option<()> {
        self.depth += 1;
        (self.depth <= MAX_NESTING).then_some(())
    }

    /// A block map whose first key is at the current position, at column `indent`. Its
    /// mark is the first key's `:`, as marked-yaml's.
    fn block_mapping(&mut self, indent: usize) -> Option<YNode<'a>> {
        self.enter()?;
        let mut mark = None;
        let mut entries: Vec<(Scalar<'a>, YNode<'a>)> = Vec::new();
        loop {
            let key = self.key()?;
            if mark.is_none() {
                mark = Some(Mark {
                    index: self.pos - 1,
                    line: self.line,
                    col: (self.pos - self.line_start) as u32,
                });
            }
            if entries.iter().any(|(k, _)| k.text == key.text) {
                return None;
            }
            // After `key:` — a value on this line, or a block node on the lines below.
            self.skip_spaces();
            let value = match self.peek() {
                None | Some(b'\n' | b'#') => {
                    self.end_line()?;
                    match self.peek_indent() {
                        Some(i) if i > indent => {
                            self.skip_to_content();
                            self.block_node(i, indent)?
                        }
                        // An empty value, or a list at the key's own indentation.
                        _ => return None,
                    }
                }
                Some(_) => {
                    let v = self.inline_value()?;
                    if self.peek_indent().is_some_and(|i| i > indent) {
                        return None;
                    }
                    v
                }
            };
            entries.push((key, value));
            match self.peek_indent() {
                Some(i) if i == indent => self.skip_to_content(),
                Some(i) if i > indent => return None,
                _ => break,
            }
        }
        self.depth -= 1;
        Some(YNode::Mapping(entries, mark))
    }

    /// A block list whose first `-` is at the current position, at column `indent`.
    fn block_sequence(&mut self, indent: usize) -> Option<YNode<'a>> {
        self.enter()?;
        let mark = self.mark();
        let mut items = Vec::new();
        loop {
            if self.peek() != Some(b'-') || !matches!(self.peek_at(1), Some(b' ' | b'\n') | None) {
                return None;
            }
            self.pos += 1;
            self.skip_spaces();
            let item = match self.peek() {
                None | Some(b'\n' | b'#') => {
                    self.end_line()?;
                    match self.peek_indent() {
                        Some(i) if i > indent => {
                            self.skip_to_content();
                            self.block_node(i, indent)?
                        }
                        _ => return None,
                    }
                }
                // `- - x` and other compact forms go to marked-yaml.
                Some(b'-' | b'?' | b':') => return None,
                Some(_) => {
                    let col = self.column();
                    if self.starts_mapping()? {
                        self.block_mapping(col)?
                    } else {
                        let v = self.inline_value()?;
                        if self.peek_indent().is_some_and(|i| i > indent) {
                            return None;
                        }
                        v
                    }
                }
            };
            items.push(item);
            match self.peek_indent() {
                Some(i) if i == indent => self.skip_to_content(),
                Some(i) if i > indent => return None,
                _ => break,
            }
        }
        self.depth -= 1;
        Some(YNode::Sequence(items, Some(mark)))
    }

    /// A block node starting at the current position (the line's first content, at column
    /// `indent`, below a key or `-` at column `parent`): a list, a map, or a value on a line
    /// of its own.
    fn block_node(&mut self, indent: usize, parent: usize) -> Option<YNode<'a>> {
        if self.peek() == Some(b'-') && matches!(self.peek_at(1), Some(b' ' | b'\n') | None) {
            self.block_sequence(indent)
        } else if self.starts_mapping()? {
            self.block_mapping(indent)
        } else {
            let v = self.inline_value()?;
            // A continued plain scalar is marked-yaml's.
            if self.peek_indent().is_some_and(|i| i > parent) {
                return None;
            }
            Some(v)
        }
    }

    /// Whether a `key:` starts at the current position (it stays there).
    fn starts_mapping(&mut self) -> Option<bool> {
        let (pos, line, start) = (self.pos, self.line, self.line_start);
        let is_key = self.key().is_some();
        self.pos = pos;
        self.line = line;
        self.line_start = start;
        Some(is_key)
    }

    /// A block map key and its `:` (followed by a space or the end of the line).
    fn key(&mut self) -> Option<Scalar<'a>> {
        let key = match self.peek()? {
            b'"' | b'\'' => self.quoted()?,
            _ => {
                let mark = self.mark();
                let start = self.pos;
                self.plain_start_ok(false)?;
                loop {
                    match self.peek() {
                        None | Some(b'\n') => return None,
                        Some(b':') if matches!(self.peek_at(1), None | Some(b' ' | b'\n')) => {
                            break;
                        }
                        Some(b' ') if self.peek_at(1) == Some(b'#') => return None,
                        // `a:b` keys are unusual: marked-yaml's.
                        Some(b':') => return None,
                        Some(_) => self.pos += 1,
                    }
                }
                let raw = self.text[start..self.pos].trim_end_matches(' ');
                if raw.is_empty() {
                    return None;
                }
                Scalar {
                    text: Cow::Borrowed(raw),
                    mark: Some(mark),
                }
            }
        };
        if key.text.len() > MAX_KEY {
            return None;
        }
        self.skip_spaces();
        if self.peek() != Some(b':') || !matches!(self.peek_at(1), None | Some(b' ' | b'\n')) {
            return None;
        }
        self.pos += 1;
        Some(key)
    }

    /// Whether a plain scalar may start here (`-1`, `-x` are plain; `- x`, `-` alone not).
    fn plain_start_ok(&self, flow: bool) -> Option<()> {
        let b = self.peek()?;
        if !is_indicator(b) {
            return Some(());
        }
        let next = self.peek_at(1)?;
        let safe = next.is_ascii_alphanumeric() || next == b'.';
        (matches!(b, b'-' | b'?' | b':') && safe && !(flow && is_flow_indicator(next)))
            .then_some(())
    }

    /// A value on the rest of the line after `key: ` or `- `: a flow collection, a quoted or
    /// a plain scalar; moves past the line's end.
    fn inline_value(&mut self) -> Option<YNode<'a>> {
        let v = match self.peek()? {
            b'{' | b'[' => self.flow_node()?,
            b'"' | b'\'' => YNode::Scalar(self.quoted()?),
            _ => {
                let mark = self.mark();
                let start = self.pos;
                self.plain_start_ok(false)?;
                loop {
                    match self.peek() {
                        None | Some(b'\n') => break,
                        Some(b' ') if self.peek_at(1) == Some(b'#') => break,
                        // `: ` would start a map on a value's line (an error), `:` at the end
                        // a key: leave both to marked-yaml.
                        Some(b':') if matches!(self.peek_at(1), None | Some(b' ' | b'\n')) => {
                            return None;
                        }
                        Some(_) => self.pos += 1,
                    }
                }
                let raw = self.text[start..self.pos].trim_end_matches(' ');
                YNode::Scalar(Scalar {
                    text: Cow::Borrowed(raw),
                    mark: Some(mark),
                })
            }
        };
        self.end_line()?;
        Some(v)
    }

    /// A flow map or list that ends on this line.
    fn flow_node(&mut self) -> Option<YNode<'a>> {
        self.enter()?;
        let mark = self.mark();
        let open = self.peek()?;
        self.pos += 1;
        let close = if open == b'{' { b'}' } else { b']' };
        let mut entries: Vec<(Scalar<'a>, YNode<'a>)> = Vec::new();
        let mut items = Vec::new();
        self.skip_spaces();
        if self.peek()? == close {
            self.pos += 1;
            self.depth -= 1;
            return Some(if open == b'{' {
                YNode::Mapping(entries, Some(mark))
            } else {
                YNode::Sequence(items, Some(mark))
            });
        }
        loop {
            // A trailing `,` before the closing bracket is marked-yaml's.
            self.skip_spaces();
            if open == b'{' {
                let key = self.flow_scalar()?;
                if key.text.len() > MAX_KEY || entries.iter().any(|(k, _)| k.text == key.text) {
                    return None;
                }
                self.skip_spaces();
                if self.peek()? != b':' || self.peek_at(1)? != b' ' {
                    return None;
                }
                self.pos += 1;
                self.skip_spaces();
                let value = self.flow_value()?;
                entries.push((key, value));
            } else {
                let item = self.flow_value()?;
                self.skip_spaces();
                // `[ a: b ]` (a one-pair map inside a list) is marked-yaml's.
                if self.peek()? == b':' {
                    return None;
                }
                items.push(item);
            }
            self.skip_spaces();
            match self.peek()? {
                b',' => self.pos += 1,
                c if c == close => {
                    self.pos += 1;
                    break;
                }
                _ => return None,
            }
        }
        self.depth -= 1;
        Some(if open == b'{' {
            YNode::Mapping(entries, Some(mark))
        } else {
            YNode::Sequence(items, Some(mark))
        })
    }

    fn flow_value(&mut self) -> Option<YNode<'a>> {
        match self.peek()? {
            b'{' | b'[' => self.flow_node(),
            _ => self.flow_scalar().map(YNode::Scalar),
        }
    }

    /// A quoted or plain scalar inside a flow collection.
    fn flow_scalar(&mut self) -> Option<Scalar<'a>> {
        match self.peek()? {
            b'"' | b'\'' => self.quoted(),
            _ => {
                let mark = self.mark();
                let start = self.pos;
                self.plain_start_ok(true)?;
                loop {
                    match self.peek()? {
                        b'\n' => return None,
                        b',' | b']' | b'}' => break,
                        b':' if self.peek_at(1) == Some(b' ') => break,
                        b' ' if self.peek_at(1) == Some(b'#') => return None,
                        // `a:b`, `{`, `[` inside a flow scalar: marked-yaml's.
                        b':' | b'{' | b'[' => return None,
                        _ => self.pos += 1,
                    }
                }
                let raw = self.text[start..self.pos].trim_end_matches(' ');
                if raw.is_empty() {
                    return None;
                }
                Some(Scalar {
                    text: Cow::Borrowed(raw),
                    mark: Some(mark),
                })
            }
        }
    }

    /// A single- or double-quoted scalar on one line.
    fn quoted(&mut self) -> Option<Scalar<'a>> {
        let mark = self.mark();
        let quote = self.peek()?;
        self.pos += 1;
        let start = self.pos;
        let mut owned: Option<String> = None;
        loop {
            let b = self.peek()?;
            match b {
                b'\n' => return None,
                b'\'' if quote == b'\'' => {
                    if self.peek_at(1) == Some(b'\'') {
                        let s = owned.get_or_insert_with(|| self.text[start..self.pos].into());
                        s.push('\'');
                        self.pos += 2;
                        continue;
                    }
                    break;
                }
                b'"' if quote == b'"' => break,
                b'\\' if quote == b'"' => {
                    let c = match self.peek_at(1)? {
                        b'\\' => '\\',
                        b'"' => '"',
                        b'/' => '/',
                        b'n' => '\n',
                        b't' => '\t',
                        b'r' => '\r',
                        b'0' => '\0',
                        b'u' => {
                            let hex = self.text.get(self.pos + 2..self.pos + 6)?;
                            if !hex.bytes().all(|h| h.is_ascii_hexdigit()) {
                                return None;
                            }
                            let c = char::from_u32(u32::from_str_radix(hex, 16).ok()?)?;
                            let s = owned.get_or_insert_with(|| self.text[start..self.pos].into());
                            s.push(c);
                            self.pos += 6;
                            continue;
                        }
                        _ => return None,
                    };
                    let s = owned.get_or_insert_with(|| self.text[start..self.pos].into());
                    s.push(c);
                    self.pos += 2;
                }
                _ => {
                    if let Some(s) = owned.as_mut() {
                        s.push(b as char);
                    }
                    self.pos += 1;
                }
            }
        }
        let text = match owned {
            Some(s) => Cow::Owned(s),
            None => Cow::Borrowed(&self.text[start..self.pos]),
        };
        self.pos += 1;
        Some(Scalar {
            text,
            mark: Some(mark),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// marked-yaml's reading of `text`, as the tree reader uses it.
    fn marked(text: &str) -> Option<YNode<'static>> {
        let opts = marked_yaml::LoaderOptions::default().error_on_duplicate_keys(true);
        marked_yaml::parse_yaml_with_options(0, text, opts)
            .ok()
            .map(|n| from_marked(&n))
    }

    /// Where the fast reader answers, it answers exactly what marked-yaml does.
    fn check_same(text: &str) -> bool {
        match read_common(text) {
            Some(fast) => {
                assert_eq!(Some(&fast), marked(text).as_ref(), "{text}");
                true
            }
            None => false,
        }
    }

    fn repo_files(dir: &str, ext: &str, out: &mut Vec<std::path::PathBuf>) {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let mut stack = vec![root.join(dir)];
        while let Some(d) = stack.pop() {
            let Ok(entries) = std::fs::read_dir(&d) else {
                continue;
            };
            for e in entries.flatten() {
                let p = e.path();
                if p.is_dir() {
                    stack.push(p);
                } else if p.extension().is_some_and(|x| x == ext) {
                    out.push(p);
                }
            }
        }
    }

    #[test]
    fn agrees_with_marked_yaml_on_the_repos_trees() {
        let mut yaml = Vec::new();
        for dir in ["trees", "bt-engine/tests/data", "fuzz/corpus/yaml_loader"] {
            repo_files(dir, "yaml", &mut yaml);
        }
        let mut read = 0;
        for p in &yaml {
            let text = std::fs::read_to_string(p).unwrap_or_default();
            if check_same(&text) {
                read += 1;
            }
        }
        assert!(
            read >= 8,
            "the fast reader read {read} of {} files",
            yaml.len()
        );
        // Every XML tree printed as YAML: the printer's output is all common YAML.
        let mut xml = Vec::new();
        for dir in ["trees", "bt-engine/tests/data", "examples"] {
            repo_files(dir, "xml", &mut xml);
        }
        let mut printed = 0;
        for p in &xml {
            let Ok((def, _)) = crate::format::parse_file(p) else {
                continue;
            };
            let text = super::super::print(&def);
            // (Files with duplicate tree IDs print to YAML that marked-yaml rejects.)
            if text.is_ascii() && marked(&text).is_some() {
                assert!(check_same(&text), "{}:\n{text}", p.display());
                printed += 1;
            }
        }
        assert!(printed >= 20, "{printed} XML trees printed");
    }

    #[test]
    fn agrees_with_marked_yaml_on_edge_cases() {
        let read = [
            "a: b\n",
            "a: b",
            "# c\n\na:   x y  # c\nb: 'it''s'\nc: \"q \\\" \\\\ \\n \\u0041\"\n",
            "a:\n  - x\n  - 'y'\n  -   z # c\n  - {}\n  - []\n",
            "a:\n  -\n    b: c\n  - d: e\n    f: g\n",
            "a: { b: c, d: [e, \"f\", { g: h }], i: -1, j: -x.5 }\n",
            "a: [ b , c ]\nd: http://x/y\ne: a#b\nf: -0.5\ng: ~\nh: null\n",
            "trees:\n  Main:\n    Sequence:\n      children:\n        - A\n        - B: { x: \"{k}\" }\n\n# end\n",
            "\"quoted key\": 1\n'k2': 2\nk3 : 3\n",
            "a:\n    b:\n            c: d\n    e: f\n",
            "a:\n  b\nc:\n  \"d\"\ne:\n  - f\n  -\n    g\n  - [h]\n",
        ];
        for text in read {
            assert!(check_same(text), "not read: {text:?}");
        }
        // Outside the common part (or errors): left to marked-yaml, whatever it makes of them.
        let left = [
            "",
            "a: &x b\n",
            "a: *x\n",
            "a: !t b\n",
            "a: |\n  text\n",
            "a: b\n  c\n",
            "a:\n- b\n",
            "a:\n",
            "a: b\na: c\n",
            "a: { b: c,\n  d: e }\n",
            "a: [b, ]\n",
            "a: { b: c, b: d }\n",
            "a:\tb\n",
            "a: b\r\n",
            "a: é\n",
            "--- \na: b\n",
            "? a\n: b\n",
            "a: - b\n",
            "- a\n",
            "a: b: c\n",
            "a: [b: c]\n",
            "a: {b:c}\n",
            "a: \"\\x41\"\n",
            "a: 'b\n  c'\n",
            "a: b # c\n  d: e\n",
            "a:\n  b\n  c\n",
            "a:\n  b\n   c\n",
            "trees:\n  Main:\n    Sequence:\n      children:\n        - AlwaysSuccess\n       - AlwaysFailure\n",
        ];
        for text in left {
            assert!(read_common(text).is_none(), "read: {text:?}");
        }
    }

    #[test]
    fn deep_nesting_goes_to_marked_yaml() {
        let mut text = String::new();
        for i in 0..(MAX_NESTING + 8) {
            text.push_str(&" ".repeat(i));
            text.push_str("a:\n");
        }
        text.push_str(&" ".repeat(MAX_NESTING + 8));
        text.push_str("b: c\n");
        assert!(read_common(&text).is_none());
        let flow = format!("a: {}{}\n", "[".repeat(2000), "]".repeat(2000));
        assert!(read_common(&flow).is_none());
    }
}
