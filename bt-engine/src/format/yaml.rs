//! The hoi-bt/1 YAML form (DESIGN.md §3 "YAML form"): `main_tree`, `include`, `trees` and
//! `models` at the top level; a node is a one-key map `Type: body` whose body holds its
//! ports and attributes (`name`, `_skipIf`, …) and, for controls and decorators,
//! `children:` (a list of nodes); a leaf without ports may be a bare string.
//!
//! Read with a one-pass reader for the common part of YAML (`reader.rs`: block maps and lists,
//! one-line flow collections, plain and quoted scalars), and with marked-yaml for everything
//! else and for every error; both keep a position for every node, so every node and attribute
//! of the resulting [`TreeDef`] has its span. All scalars are read as text (a port literal `3`
//! is the string `"3"`, exactly as the XML attribute `num_cycles="3"`).

use std::fmt::Write as _;

use marked_yaml::{LoadError, LoaderOptions};

use crate::def::{
    Attribute, BehaviorTreeDef, FileId, IncludeDef, ModelDef, NodeDef, NodeKind, PortModelDef,
    SourceMap, Span, TreeDef,
};
use crate::diagnostic::Diagnostic;
use crate::port::PortDirection;

use super::xml::MAX_DEPTH;

mod reader;

use reader::{Mark, Scalar, YNode};

/// The format name written as `format: hoi-bt/1`.
pub const FORMAT_NAME: &str = "hoi-bt/1";

/// Flow collections (`[`, `{`) may nest at most this deep before the parser is asked.
const MAX_FLOW_NESTING: usize = 512;

const TOP_KEYS: [&str; 5] = ["format", "main_tree", "include", "trees", "models"];
const MODEL_KEYS: [&str; 2] = ["kind", "ports"];
const PORT_KEYS: [&str; 5] = ["name", "direction", "type", "default", "description"];

struct Ctx<'s> {
    file: FileId,
    sources: &'s SourceMap,
    /// Whether the text is ASCII (byte offsets are character indices).
    ascii: bool,
    diags: Vec<Diagnostic>,
}

impl Ctx<'_> {
    /// The span of a node starting at `mark`, `len` bytes long (clamped to the text).
    fn span_of(&self, mark: Option<Mark>, len: usize) -> Span {
        let Some(src) = self.sources.get(self.file) else {
            return Span::default();
        };
        match mark {
            Some(m) => {
                let (line, col) = (m.line, m.col);
                // The mark has the line and column; only the byte offset is left to find
                // (it is the character index when the text is ASCII).
                let start = if self.ascii {
                    m.index.min(src.text.len())
                } else {
                    src.offset_of(line, col)
                };
                let end = (start + len).min(src.text.len());
                Span {
                    file: self.file,
                    start: start as u32,
                    end: end as u32,
                    line,
                    col,
                }
            }
            None => self.sources.span(self.file, 0, 0),
        }
    }

    /// The span of a scalar: its text (quotes excluded where it was quoted).
    fn scalar_span(&self, s: &Scalar) -> Span {
        let mut span = self.span_of(s.mark, s.as_str().len());
        if let Some(src) = self.sources.get(self.file) {
            let at = span.start as usize;
            if matches!(src.text.as_bytes().get(at), Some(b'"' | b'\'')) && !s.as_str().is_empty() {
                let start = (at + 1).min(src.text.len());
                let end = (start + s.as_str().len()).min(src.text.len());
                span.start = start as u32;
                span.end = end as u32;
                span.col += 1;
            }
        }
        span
    }

    fn node_span(&self, n: &YNode) -> Span {
        match n {
            YNode::Scalar(s) => self.scalar_span(s),
            other => self.span_of(other.mark(), 1),
        }
    }

    fn error(&mut self, span: Span, message: impl Into<String>, label: impl Into<String>) {
        self.diags.push(Diagnostic::at(span, message, label));
    }
}

fn kind_name(n: &YNode) -> &'static str {
    match n {
        YNode::Scalar(_) => "a scalar",
        YNode::Mapping(..) => "a map",
        YNode::Sequence(..) => "a list",
    }
}

/// The deepest `[`/`{` nesting of `text` outside quotes and comments (an over-estimate is
/// fine: it only guards the parser against pathological input).
fn flow_nesting(text: &str) -> usize {
    let (mut depth, mut max) = (0usize, 0usize);
    let mut quote: Option<char> = None;
    let mut comment = false;
    let mut prev = ' ';
    for c in text.chars() {
        if comment {
            comment = c != '\n';
        } else if let Some(q) = quote {
            if c == q {
                quote = None;
            }
        } else {
            match c {
                '"' | '\'' => quote = Some(c),
                '#' if prev.is_whitespace() => comment = true,
                '[' | '{' => {
                    depth += 1;
                    max = max.max(depth);
                }
                ']' | '}' => depth = depth.saturating_sub(1),
                '\n' => {}
                _ => {}
            }
        }
        prev = c;
    }
    max
}

/// Parses one hoi-bt/1 YAML document into a [`TreeDef`]. `sources` must already hold
/// `text` as `file`.
pub fn parse(text: &str, file: FileId, sources: &SourceMap) -> Result<TreeDef, Vec<Diagnostic>> {
    let mut cx = Ctx {
        file,
        sources,
        ascii: text.is_ascii(),
        diags: Vec::new(),
    };
    let root = match reader::read_common(text) {
        Some(root) => root,
        None => match read_marked(&mut cx, text) {
            Some(root) => root,
            None => return Err(cx.diags),
        },
    };
    let mut def = TreeDef {
        file,
        ..TreeDef::default()
    };
    let Some(top) = root.as_mapping() else {
        let span = cx.node_span(&root);
        cx.error(
            span,
            "a hoi-bt/1 tree file is a map with `trees:`",
            "expected a map",
        );
        return Err(cx.diags);
    };
    for (k, v) in top.iter() {
        let kspan = cx.scalar_span(k);
        match k.as_str() {
            "format" => match v.as_scalar() {
                Some(s) if s.as_str() == FORMAT_NAME => {}
                _ => {
                    let span = cx.node_span(v);
                    cx.error(
                        span,
                        format!("`format` must be `{FORMAT_NAME}`"),
                        "unsupported format",
                    );
                }
            },
            "main_tree" => match v.as_scalar() {
                Some(s) => def.main_tree = Some(s.as_str().to_string()),
                None => {
                    let span = cx.node_span(v);
                    cx.error(span, "`main_tree` must be a tree ID", "expected a name");
                }
            },
            "include" => parse_includes(&mut cx, v, &mut def.includes),
            "trees" => parse_trees(&mut cx, v, &mut def.trees),
            "models" => parse_models(&mut cx, v, &mut def.models),
            other => {
                let d = Diagnostic::at(
                    kspan,
                    format!("unknown top-level key `{other}`"),
                    "not a hoi-bt/1 key",
                )
                .suggest(other, TOP_KEYS);
                cx.diags.push(d);
            }
        }
    }
    if cx.diags.is_empty() {
        Ok(def)
    } else {
        Err(cx.diags)
    }
}

/// Reads `text` with marked-yaml (any YAML; the errors with their positions).
fn read_marked(cx: &mut Ctx, text: &str) -> Option<YNode<'static>> {
    let (file, sources) = (cx.file, cx.sources);
    if flow_nesting(text) > MAX_FLOW_NESTING {
        let span = sources.span(file, 0, 0);
        cx.error(
            span,
            format!("malformed YAML: `[`/`{{` nest more than {MAX_FLOW_NESTING} levels deep"),
            "too deep",
        );
        return None;
    }
    let opts = LoaderOptions::default().error_on_duplicate_keys(true);
    // marked-yaml has internal assertions; a bug there must not take the caller down.
    let parsed = std::panic::catch_unwind(|| {
        marked_yaml::parse_yaml_with_options(file.0 as usize, text, opts)
    });
    match parsed {
        Ok(Ok(n)) => Some(reader::from_marked(&n)),
        Ok(Err(e)) => {
            let d = load_error(cx, &e);
            cx.diags.push(d);
            None
        }
        Err(_) => {
            let span = sources.span(file, 0, 0);
            cx.error(span, "malformed YAML: the parser failed", "here");
            None
        }
    }
}

fn load_error(cx: &Ctx, e: &LoadError) -> Diagnostic {
    let at = |m: &marked_yaml::Marker| {
        cx.span_of(
            Some(Mark {
                index: m.character(),
                line: m.line() as u32,
                col: m.column() as u32,
            }),
            1,
        )
    };
    match e {
        LoadError::ScanError(m, se) => {
            Diagnostic::at(at(m), format!("malformed YAML: {}", se.info()), "here")
                .with_help("check the indentation and the quoting on this line and the one above")
        }
        LoadError::TopLevelMustBeMapping(m) | LoadError::TopLevelMustBeSequence(m) => {
            Diagnostic::at(
                at(m),
                "a hoi-bt/1 tree file is a map with `trees:`",
                "expected a map",
            )
        }
        LoadError::UnexpectedAnchor(m) => Diagnostic::at(
            at(m),
            "malformed YAML: anchors and aliases are not supported in tree files",
            "anchor",
        ),
        LoadError::MappingKeyMustBeScalar(m) => Diagnostic::at(
            at(m),
            "malformed YAML: map keys must be plain names",
            "not a scalar key",
        ),
        LoadError::UnexpectedTag(m) => Diagnostic::at(
            at(m),
            "malformed YAML: tags (`!x`) are not supported in tree files",
            "tag",
        ),
        LoadError::DuplicateKey(inner) => {
            let first = cx.scalar_span(&reader::scalar_of(&inner.prev_key));
            let where_ = cx
                .sources
                .get(first.file)
                .map(|f| format!("{}:{}:{}", f.name, first.line, first.col))
                .unwrap_or_default();
            Diagnostic::at(
                cx.scalar_span(&reader::scalar_of(&inner.key)),
                format!(
                    "malformed YAML: the key `{}` appears twice in one map (first at {where_})",
                    inner.key.as_str()
                ),
                "second occurrence",
            )
        }
    }
}

fn parse_includes(cx: &mut Ctx, v: &YNode, out: &mut Vec<IncludeDef>) {
    let items: Vec<&YNode> = match v {
        YNode::Sequence(s, _) => s.iter().collect(),
        YNode::Scalar(_) => vec![v],
        YNode::Mapping(..) => {
            let span = cx.node_span(v);
            cx.error(
                span,
                "`include` is a list of paths",
                "expected a list of paths",
            );
            return;
        }
    };
    for item in items {
        match item.as_scalar() {
            Some(s) => out.push(IncludeDef {
                path: s.as_str().to_string(),
                span: cx.scalar_span(s),
            }),
            None => {
                let span = cx.node_span(item);
                cx.error(
                    span,
                    format!("an include is a path, found {}", kind_name(item)),
                    "expected a path",
                );
            }
        }
    }
}

fn parse_trees(cx: &mut Ctx, v: &YNode, out: &mut Vec<BehaviorTreeDef>) {
    let Some(map) = v.as_mapping() else {
        let span = cx.node_span(v);
        cx.error(
            span,
            "`trees` is a map from tree ID to its root node",
            "expected a map",
        );
        return;
    };
    for (id, body) in map.iter() {
        let span = cx.scalar_span(id);
        if let Some(root) = parse_node(cx, body, 1) {
            out.push(BehaviorTreeDef {
                id: id.as_str().to_string(),
                root,
                span,
            });
        }
    }
}

/// Whether `name` can be written as an XML attribute name (and so round-trips).
fn is_attribute_name(name: &str) -> bool {
    let mut chars = name.chars();
    let Some(first) = chars.next() else {
        return false;
    };
    (first.is_alphabetic() || first == '_')
        && chars.all(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | '.'))
}

fn parse_node(cx: &mut Ctx, n: &YNode, depth: usize) -> Option<NodeDef> {
    let span = cx.node_span(n);
    if depth > MAX_DEPTH {
        cx.error(
            span,
            format!("trees may nest at most {MAX_DEPTH} levels deep"),
            "too deep",
        );
        return None;
    }
    let map = match n {
        YNode::Scalar(s) => {
            if s.as_str().is_empty() {
                cx.error(span, "a node needs a type name", "empty node");
                return None;
            }
            return Some(NodeDef {
                span: cx.scalar_span(s),
                ..NodeDef::new(s.as_str())
            });
        }
        YNode::Sequence(..) => {
            cx.error(
                span,
                "a node is `Type: body` or a bare type name, found a list",
                "not a node",
            );
            return None;
        }
        YNode::Mapping(m, _) => m,
    };
    let mut entries = map.iter();
    let (Some((ty, body)), None) = (entries.next(), entries.next()) else {
        cx.diags.push(
            Diagnostic::at(
                span,
                format!(
                    "a node is a one-key map `Type: body`, found {} keys",
                    map.len()
                ),
                "not one node",
            )
            .with_help("put several nodes in the `children:` list of a control node"),
        );
        return None;
    };
    if ty.as_str().is_empty() {
        cx.error(span, "a node needs a type name", "empty node type");
        return None;
    }
    let mut node = NodeDef {
        span: cx.scalar_span(ty),
        ..NodeDef::new(ty.as_str())
    };
    match body {
        YNode::Scalar(s) if s.as_str().is_empty() || s.as_str() == "~" => {}
        YNode::Mapping(b, _) => parse_body(cx, b, &mut node, depth),
        other => {
            let bspan = cx.node_span(other);
            cx.diags.push(
                Diagnostic::at(
                    bspan,
                    format!(
                        "the body of `{}` must be a map of ports and `children:`, found {}",
                        ty.as_str(),
                        kind_name(other)
                    ),
                    "expected a map",
                )
                .with_help(format!("write `{}: {{ port: value }}`", ty.as_str())),
            );
        }
    }
    Some(node)
}

fn parse_body(cx: &mut Ctx, body: &[(Scalar, YNode)], node: &mut NodeDef, depth: usize) {
    for (k, v) in body.iter() {
        let key = k.as_str();
        let kspan = cx.scalar_span(k);
        if key == "children" {
            match v {
                YNode::Sequence(items, _) => {
                    for item in items.iter() {
                        if let Some(c) = parse_node(cx, item, depth + 1) {
                            node.children.push(c);
                        }
                    }
                }
                YNode::Scalar(s) if s.as_str().is_empty() => {}
                other => {
                    let span = cx.node_span(other);
                    cx.error(
                        span,
                        format!("`children` is a list of nodes, found {}", kind_name(other)),
                        "expected a list",
                    );
                }
            }
            continue;
        }
        let Some(value) = v.as_scalar() else {
            let span = cx.node_span(v);
            cx.diags.push(
                Diagnostic::at(
                    span,
                    format!(
                        "the value of `{key}` must be a scalar, found {}",
                        kind_name(v)
                    ),
                    "expected a value",
                )
                .with_help("quote values that contain `{`, `[`, `:` or `#`"),
            );
            continue;
        };
        if key == "name" {
            node.name = Some(value.as_str().to_string());
            continue;
        }
        if key == "ID" && node.type_name != "SubTree" {
            cx.diags.push(
                Diagnostic::at(
                    kspan,
                    format!("`ID` is not allowed on `{}`", node.type_name),
                    "remove this key",
                )
                .with_help("only `SubTree` takes an `ID` (the tree to run)"),
            );
            continue;
        }
        if !is_attribute_name(key) {
            cx.error(
                kspan,
                format!("`{key}` is not a valid port or attribute name"),
                "invalid name",
            );
            continue;
        }
        node.attributes.push(Attribute {
            name: key.to_string(),
            value: value.as_str().to_string(),
            span: kspan,
            value_span: cx.scalar_span(value),
        });
    }
}

fn parse_kind(s: &str) -> Option<NodeKind> {
    NodeKind::from_element(s).or(match s {
        "action" => Some(NodeKind::Action),
        "condition" => Some(NodeKind::Condition),
        "control" => Some(NodeKind::Control),
        "decorator" => Some(NodeKind::Decorator),
        "subtree" => Some(NodeKind::SubTree),
        _ => None,
    })
}

fn parse_direction(s: &str) -> Option<PortDirection> {
    match s {
        "input" | "in" => Some(PortDirection::Input),
        "output" | "out" => Some(PortDirection::Output),
        "inout" => Some(PortDirection::InOut),
        _ => None,
    }
}

fn parse_models(cx: &mut Ctx, v: &YNode, out: &mut Vec<ModelDef>) {
    let Some(map) = v.as_mapping() else {
        let span = cx.node_span(v);
        cx.error(
            span,
            "`models` is a map from node type or tree ID to its model",
            "expected a map",
        );
        return;
    };
    for (id, body) in map.iter() {
        let span = cx.scalar_span(id);
        let mut model = ModelDef {
            kind: NodeKind::SubTree,
            id: id.as_str().to_string(),
            ports: Vec::new(),
            span,
        };
        match body {
            YNode::Scalar(s) if s.as_str().is_empty() => {}
            YNode::Mapping(b, _) => {
                for (k, v) in b.iter() {
                    let kspan = cx.scalar_span(k);
                    match k.as_str() {
                        "kind" => match v.as_scalar().and_then(|s| parse_kind(s.as_str())) {
                            Some(kind) => model.kind = kind,
                            None => {
                                let vspan = cx.node_span(v);
                                cx.error(
                                    vspan,
                                    "`kind` is one of Action, Condition, Control, Decorator, SubTree",
                                    "unknown kind",
                                );
                            }
                        },
                        "ports" => match v {
                            YNode::Sequence(ps, _) => {
                                for p in ps.iter() {
                                    if let Some(port) = parse_port(cx, p) {
                                        model.ports.push(port);
                                    }
                                }
                            }
                            other => {
                                let vspan = cx.node_span(other);
                                cx.error(vspan, "`ports` is a list of ports", "expected a list");
                            }
                        },
                        other => {
                            let d = Diagnostic::at(
                                kspan,
                                format!("unknown key `{other}` in a model"),
                                "not a model key",
                            )
                            .suggest(other, MODEL_KEYS);
                            cx.diags.push(d);
                        }
                    }
                }
            }
            other => {
                let vspan = cx.node_span(other);
                cx.error(
                    vspan,
                    "a model is a map with `kind` and `ports`",
                    "expected a map",
                );
            }
        }
        out.push(model);
    }
}

fn parse_port(cx: &mut Ctx, p: &YNode) -> Option<PortModelDef> {
    let pspan = cx.node_span(p);
    let Some(map) = p.as_mapping() else {
        cx.error(
            pspan,
            "a port is a map `{ name: …, direction: input, type: … }`",
            "expected a map",
        );
        return None;
    };
    let mut name = None;
    let mut port = PortModelDef {
        name: String::new(),
        direction: PortDirection::Input,
        type_name: None,
        default: None,
        description: None,
        span: pspan,
    };
    for (k, v) in map.iter() {
        let kspan = cx.scalar_span(k);
        let Some(s) = v.as_scalar() else {
            let vspan = cx.node_span(v);
            cx.error(
                vspan,
                format!("the value of `{}` must be a scalar", k.as_str()),
                "expected a value",
            );
            continue;
        };
        let text = s.as_str().to_string();
        match k.as_str() {
            "name" => {
                port.span = cx.scalar_span(s);
                name = Some(text);
            }
            "direction" => match parse_direction(&text) {
                Some(d) => port.direction = d,
                None => {
                    let vspan = cx.scalar_span(s);
                    cx.error(
                        vspan,
                        format!("`{text}` is not a direction (input, output or inout)"),
                        "unknown direction",
                    );
                }
            },
            "type" => port.type_name = Some(text),
            "default" => port.default = Some(text),
            "description" => port.description = Some(text),
            other => {
                let d = Diagnostic::at(
                    kspan,
                    format!("unknown key `{other}` in a port"),
                    "not a port key",
                )
                .suggest(other, PORT_KEYS);
                cx.diags.push(d);
            }
        }
    }
    match name {
        Some(n) => {
            port.name = n;
            Some(port)
        }
        None => {
            cx.error(pspan, "a port needs a `name`", "no name");
            None
        }
    }
}

// ---------------------------------------------------------------------------------------
// Printing

/// Whether `s` may be written as a plain (unquoted) scalar. `flow` adds the characters
/// that end a scalar inside `{ … }` and `[ … ]`.
fn plain_ok(s: &str, flow: bool) -> bool {
    let Some(first) = s.chars().next() else {
        return false;
    };
    if s != s.trim() || s == "~" || s.eq_ignore_ascii_case("null") {
        return false;
    }
    if "-?:,[]{}#&*!|>'\"%@`".contains(first) {
        // `-x` and `?x`, `:x` are plain in YAML 1.2 but not everywhere; quote them.
        return false;
    }
    if s.contains(": ") || s.contains(" #") || s.ends_with(':') {
        return false;
    }
    if flow && s.contains([',', '[', ']', '{', '}', ':']) {
        return false;
    }
    s.chars()
        .all(|c| !c.is_control() && !matches!(c, '\u{feff}' | '\u{2028}' | '\u{2029}'))
}

/// `s` as a YAML scalar: plain where that reads back as the same text, else double-quoted.
fn scalar(s: &str, flow: bool) -> String {
    if plain_ok(s, flow) {
        return s.to_string();
    }
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if c.is_control() || matches!(c, '\u{feff}' | '\u{2028}' | '\u{2029}') => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn pad(out: &mut String, n: usize) {
    out.extend(std::iter::repeat_n(' ', n));
}

/// Printed keys longer than this use YAML's explicit `? key` form (implicit keys are
/// limited to 1024 characters).
const MAX_IMPLICIT_KEY: usize = 512;

/// Writes a block-mapping key and its `:` (the key starts at column `indent`).
fn write_key(out: &mut String, key: &str, indent: usize) {
    if key.chars().count() <= MAX_IMPLICIT_KEY {
        out.push_str(key);
    } else {
        out.push_str("? ");
        out.push_str(key);
        out.push('\n');
        pad(out, indent);
    }
    out.push(':');
}

/// The `{ key: value, … }` pairs of a leaf: its name, then its attributes.
fn flow_pairs(n: &NodeDef) -> Vec<String> {
    let mut pairs = Vec::new();
    if let Some(name) = &n.name {
        pairs.push(format!("name: {}", scalar(name, true)));
    }
    for a in &n.attributes {
        pairs.push(format!(
            "{}: {}",
            scalar(&a.name, true),
            scalar(&a.value, true)
        ));
    }
    pairs
}

/// Writes a node whose key starts at the current position, which is column `indent`.
fn write_node(out: &mut String, n: &NodeDef, indent: usize) {
    let ty = scalar(&n.type_name, false);
    if n.children.is_empty() {
        let pairs = flow_pairs(n);
        if pairs.is_empty() {
            out.push_str(&ty);
            out.push('\n');
        } else {
            write_key(out, &ty, indent);
            let _ = writeln!(out, " {{ {} }}", pairs.join(", "));
        }
        return;
    }
    write_key(out, &ty, indent);
    out.push('\n');
    if let Some(name) = &n.name {
        pad(out, indent + 2);
        let _ = writeln!(out, "name: {}", scalar(name, false));
    }
    for a in &n.attributes {
        pad(out, indent + 2);
        let _ = writeln!(
            out,
            "{}: {}",
            scalar(&a.name, false),
            scalar(&a.value, false)
        );
    }
    pad(out, indent + 2);
    out.push_str("children:\n");
    for c in &n.children {
        pad(out, indent + 4);
        out.push_str("- ");
        write_node(out, c, indent + 6);
    }
}

/// Prints a [`TreeDef`] in the hoi-bt/1 YAML form; [`parse`] reads it back to an equal
/// definition. (A port called `children` cannot be written in this form.)
pub fn print(def: &TreeDef) -> String {
    let mut out = String::new();
    if let Some(m) = &def.main_tree {
        let _ = writeln!(out, "main_tree: {}", scalar(m, false));
    }
    if !def.includes.is_empty() {
        let paths: Vec<_> = def.includes.iter().map(|i| scalar(&i.path, true)).collect();
        let _ = writeln!(out, "include: [{}]", paths.join(", "));
    }
    if def.trees.is_empty() {
        out.push_str("trees: {}\n");
    } else {
        out.push_str("trees:\n");
        for t in &def.trees {
            pad(&mut out, 2);
            write_key(&mut out, &scalar(&t.id, false), 2);
            out.push('\n');
            pad(&mut out, 4);
            write_node(&mut out, &t.root, 4);
        }
    }
    if !def.models.is_empty() {
        out.push_str("models:\n");
        for m in &def.models {
            pad(&mut out, 2);
            write_key(&mut out, &scalar(&m.id, false), 2);
            out.push('\n');
            pad(&mut out, 4);
            let _ = writeln!(out, "kind: {}", m.kind.as_str());
            if m.ports.is_empty() {
                continue;
            }
            pad(&mut out, 4);
            out.push_str("ports:\n");
            for p in &m.ports {
                let mut pairs = vec![
                    format!("name: {}", scalar(&p.name, true)),
                    format!("direction: {}", p.direction.as_str()),
                ];
                if let Some(t) = &p.type_name {
                    pairs.push(format!("type: {}", scalar(t, true)));
                }
                if let Some(d) = &p.default {
                    pairs.push(format!("default: {}", scalar(d, true)));
                }
                if let Some(d) = &p.description {
                    pairs.push(format!("description: {}", scalar(d, true)));
                }
                pad(&mut out, 6);
                let _ = writeln!(out, "- {{ {} }}", pairs.join(", "));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_str(text: &str) -> Result<TreeDef, Vec<Diagnostic>> {
        let mut sm = SourceMap::new();
        let f = sm.add_text("t.yaml", None, text);
        parse(text, f, &sm)
    }

    const DESIGN_EXAMPLE: &str = r#"main_tree: Main                      # <root main_tree_to_execute="Main">
include: [subtrees/grasp.yaml]       # <include path=…/>
trees:
  Main:                              # <BehaviorTree ID="Main">
    Sequence:
      name: serve
      children:
        - ScriptCondition: { code: "ready == true" }
        - SubTree: { ID: Grasp, target: "{cup_pose}" }
        - AlwaysSuccess
models:                              # <TreeNodesModel>
  Grasp: { ports: [ { name: target, direction: input, type: Pose } ] }
"#;

    #[test]
    fn reads_the_design_example_with_spans() {
        let t = parse_str(DESIGN_EXAMPLE).unwrap();
        assert_eq!(t.main_tree.as_deref(), Some("Main"));
        assert_eq!(t.includes[0].path, "subtrees/grasp.yaml");
        let root = &t.trees[0].root;
        assert_eq!(
            (root.type_name.as_str(), root.name.as_deref()),
            ("Sequence", Some("serve"))
        );
        assert_eq!((root.span.line, root.span.col), (5, 5));
        let cond = &root.children[0];
        assert_eq!(cond.attr("code").unwrap().value, "ready == true");
        let code = cond.attr("code").unwrap();
        assert_eq!((code.span.line, code.span.col), (8, 30));
        assert_eq!((code.value_span.line, code.value_span.col), (8, 37));
        let sub = &root.children[1];
        assert_eq!(sub.attr("target").unwrap().value, "{cup_pose}");
        assert_eq!(root.children[2].type_name, "AlwaysSuccess");
        assert_eq!(
            (root.children[2].span.line, root.children[2].span.col),
            (10, 11)
        );
        let m = &t.models[0];
        assert_eq!((m.kind, m.id.as_str()), (NodeKind::SubTree, "Grasp"));
        assert_eq!(m.ports[0].type_name.as_deref(), Some("Pose"));
    }

    #[test]
    fn prints_and_reads_back_equal() {
        let t = parse_str(DESIGN_EXAMPLE).unwrap();
        let printed = print(&t);
        let back = parse_str(&printed).unwrap_or_else(|e| panic!("{printed}\n{e:?}"));
        assert_eq!(back, t, "{printed}");
    }

    #[test]
    fn malformed_yaml_has_the_parser_position() {
        let e = parse_str("trees:\n  Main:\n    Sequence: [\n").unwrap_err();
        assert!(e[0].message.starts_with("malformed YAML"), "{e:?}");
        assert!(e[0].span.unwrap().line >= 3);
    }

    #[test]
    fn structural_errors() {
        let e = parse_str("trees:\n  Main:\n    A: {}\n    B: {}\n").unwrap_err();
        assert!(e[0].message.contains("one-key map"), "{e:?}");
        let e = parse_str("tres: {}\n").unwrap_err();
        assert_eq!(e[0].help.as_deref(), Some("did you mean `trees`?"));
        let e = parse_str("trees:\n  M:\n    Sequence: { ID: x }\n").unwrap_err();
        assert!(e[0].message.contains("`ID`"));
        assert!(parse_str(&"[".repeat(100_000)).is_err());
        // Found by the fuzzer: an empty key is not a node type.
        let e = parse_str("trees:\n  back:\n       :\n").unwrap_err();
        assert!(e[0].message.contains("type name"), "{e:?}");
    }

    #[test]
    fn long_keys_use_the_explicit_form() {
        // Found by the fuzzer: escaping made a tree ID longer than YAML's implicit-key limit.
        let id = "\u{14}".repeat(300);
        let ty = "T".repeat(1500);
        let mut t = TreeDef::default();
        t.trees.push(BehaviorTreeDef {
            id: id.clone(),
            root: NodeDef::new(ty.as_str())
                .with_attr("a", "1")
                .with_child(NodeDef::new(ty.as_str()).with_attr("b", "2")),
            span: Span::default(),
        });
        t.models.push(ModelDef {
            kind: NodeKind::Action,
            id,
            ports: Vec::new(),
            span: Span::default(),
        });
        let printed = print(&t);
        assert_eq!(parse_str(&printed).unwrap(), t, "{printed}");
    }

    #[test]
    fn scalars_quote_only_when_needed() {
        assert_eq!(scalar("abc", true), "abc");
        assert_eq!(scalar("{key}", false), "\"{key}\"");
        assert_eq!(scalar("", false), "\"\"");
        assert_eq!(scalar("a, b", true), "\"a, b\"");
        assert_eq!(scalar("a\nb\"", false), "\"a\\nb\\\"\"");
    }
}
