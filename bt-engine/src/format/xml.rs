//! BehaviorTree.CPP v4 XML: `<root BTCPP_format="4">`, `<BehaviorTree ID>`, `<include>`,
//! `<TreeNodesModel>`, compact (`<Sequence>`) and explicit (`<Action ID="X">`) node elements.

use roxmltree::{Document, Node, ParsingOptions};

use crate::def::{
    Attribute, BehaviorTreeDef, FileId, IncludeDef, ModelDef, NodeDef, NodeKind, PortModelDef,
    SourceMap, Span, TreeDef,
};
use crate::diagnostic::Diagnostic;
use crate::port::PortDirection;

/// BehaviorTree.CPP's nesting limit (`kMaxNestingDepth`).
pub const MAX_DEPTH: usize = 256;

struct Ctx<'s> {
    file: FileId,
    sources: &'s SourceMap,
    text: &'s str,
    /// The last position computed: (byte offset, line, column). Spans are asked for in
    /// document order, so each is found by scanning on from the previous one.
    cursor: std::cell::Cell<(usize, u32, u32)>,
    diags: Vec<Diagnostic>,
}

impl Ctx<'_> {
    fn span(&self, range: std::ops::Range<usize>) -> Span {
        let (at, line, col) = self.cursor.get();
        let start = range.start;
        let Some(seg) = self.text.get(at..start).filter(|_| start >= at) else {
            return self.sources.span(self.file, range.start, range.end);
        };
        let (line, col) = match seg.rfind('\n') {
            Some(i) => {
                let lines = seg.bytes().filter(|b| *b == b'\n').count() as u32;
                (line + lines, seg[i + 1..].chars().count() as u32 + 1)
            }
            None => (line, col + seg.chars().count() as u32),
        };
        self.cursor.set((start, line, col));
        Span {
            file: self.file,
            start: start as u32,
            end: range.end.max(start) as u32,
            line,
            col,
        }
    }

    fn elem_span(&self, n: Node) -> Span {
        // The start tag's name: `<Name` — what the user reads as "the node".
        let start = n.range().start;
        let name_len = n.tag_name().name().len() + 1;
        self.span(start..start + name_len)
    }

    fn error(&mut self, span: Span, message: impl Into<String>, label: impl Into<String>) {
        self.diags.push(Diagnostic::at(span, message, label));
    }
}

/// Parses one XML document into a [`TreeDef`]. `sources` must already hold `text` as `file`.
pub fn parse(text: &str, file: FileId, sources: &SourceMap) -> Result<TreeDef, Vec<Diagnostic>> {
    let opts = ParsingOptions {
        allow_dtd: false,
        ..ParsingOptions::default()
    };
    let doc = match Document::parse_with_options(text, opts) {
        Ok(d) => d,
        Err(e) => {
            let pos = e.pos();
            let f = sources.get(file);
            let offset = f.map(|f| f.offset_of(pos.row, pos.col)).unwrap_or(0);
            let span = sources.span(file, offset, offset + 1);
            return Err(vec![
                Diagnostic::at(span, format!("malformed XML: {e}"), "here")
                    .with_help("check the element above for an unclosed tag or a stray character"),
            ]);
        }
    };
    let mut cx = Ctx {
        file,
        sources,
        text,
        cursor: std::cell::Cell::new((0, 1, 1)),
        diags: Vec::new(),
    };
    let root = doc.root_element();
    let mut def = TreeDef {
        file,
        ..TreeDef::default()
    };
    if root.tag_name().name() != "root" {
        let span = cx.elem_span(root);
        cx.diags.push(
            Diagnostic::at(
                span,
                format!(
                    "the XML must have a root element called <root>, found <{}>",
                    root.tag_name().name()
                ),
                "expected <root>",
            )
            .with_help("wrap the trees in <root BTCPP_format=\"4\"> … </root>"),
        );
        return Err(cx.diags);
    }
    for a in root.attributes() {
        match a.name() {
            "BTCPP_format" => def.format = Some(a.value().to_string()),
            "main_tree_to_execute" => def.main_tree = Some(a.value().to_string()),
            _ => {}
        }
    }
    if let Some(fmt) = &def.format {
        if fmt != "4" {
            let a = root.attributes().find(|a| a.name() == "BTCPP_format");
            let span = a
                .map(|a| cx.span(a.range_value()))
                .unwrap_or(cx.elem_span(root));
            cx.diags.push(
                Diagnostic::at(
                    span,
                    format!("BTCPP_format=\"{fmt}\" is not supported; this loader reads format 4"),
                    "unsupported format",
                )
                .with_help("convert the file with BehaviorTree.CPP's migration guide (3.x → 4.x)"),
            );
        }
    }
    let tree_elems: Vec<_> = root
        .children()
        .filter(|c| c.is_element() && c.tag_name().name() == "BehaviorTree")
        .collect();
    let mut models_seen = 0;
    for child in root.children().filter(Node::is_element) {
        match child.tag_name().name() {
            "include" => parse_include(&mut cx, child, &mut def),
            "BehaviorTree" => {
                if let Some(t) = parse_tree(&mut cx, child, tree_elems.len(), def.trees.len()) {
                    def.trees.push(t);
                }
            }
            "TreeNodesModel" => {
                models_seen += 1;
                if models_seen > 1 {
                    let span = cx.elem_span(child);
                    cx.error(
                        span,
                        "only one <TreeNodesModel> is allowed per file",
                        "second model",
                    );
                }
                parse_models(&mut cx, child, &mut def.models);
            }
            other => {
                let span = cx.elem_span(child);
                let d = Diagnostic::at(
                    span,
                    format!("unexpected element <{other}> in <root>"),
                    "not allowed here",
                )
                .suggest(other, ["BehaviorTree", "include", "TreeNodesModel"]);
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

fn parse_include(cx: &mut Ctx, n: Node, def: &mut TreeDef) {
    let span = cx.elem_span(n);
    if n.attribute("ros_pkg").is_some() {
        cx.diags.push(
            Diagnostic::at(span, "`ros_pkg` includes need a ROS build", "ros_pkg here")
                .with_help("use a `path` relative to this file instead"),
        );
        return;
    }
    match n.attribute("path") {
        Some(p) => def.includes.push(IncludeDef {
            path: p.to_string(),
            span,
        }),
        None => cx.error(span, "<include> needs a `path` attribute", "no path"),
    }
}

fn parse_tree(cx: &mut Ctx, n: Node, count: usize, index: usize) -> Option<BehaviorTreeDef> {
    let span = cx.elem_span(n);
    let id = match n.attribute("ID") {
        Some(id) => id.to_string(),
        None if count == 1 => format!("BehaviorTree_{index}"),
        None => {
            cx.error(
                span,
                "<BehaviorTree> needs an `ID` when the file has more than one tree",
                "no ID",
            );
            return None;
        }
    };
    let kids: Vec<_> = n.children().filter(Node::is_element).collect();
    if kids.len() != 1 {
        cx.diags.push(
            Diagnostic::at(
                span,
                format!(
                    "<BehaviorTree ID=\"{id}\"> must have exactly one child, found {}",
                    kids.len()
                ),
                "here",
            )
            .with_help("wrap several nodes in a <Sequence> or another control node"),
        );
        return None;
    }
    let root = parse_node(cx, kids[0], 1)?;
    Some(BehaviorTreeDef { id, root, span })
}

const EXPLICIT: [&str; 4] = ["Action", "Condition", "Control", "Decorator"];

fn parse_node(cx: &mut Ctx, n: Node, depth: usize) -> Option<NodeDef> {
    let span = cx.elem_span(n);
    if depth > MAX_DEPTH {
        cx.error(
            span,
            format!("trees may nest at most {MAX_DEPTH} levels deep"),
            "too deep",
        );
        return None;
    }
    let tag = n.tag_name().name();
    let explicit = EXPLICIT.contains(&tag);
    let type_name = if explicit {
        match n.attribute("ID") {
            Some(id) => id.to_string(),
            None => {
                cx.error(
                    span,
                    format!("<{tag}> needs an `ID` attribute naming the node type"),
                    "no ID",
                );
                return None;
            }
        }
    } else {
        tag.to_string()
    };
    let mut node = NodeDef {
        type_name,
        name: None,
        attributes: Vec::new(),
        children: Vec::new(),
        span,
    };
    for a in n.attributes() {
        let name = a.name();
        if name == "name" {
            node.name = Some(a.value().to_string());
            continue;
        }
        if name == "ID" {
            if explicit {
                continue;
            }
            if tag != "SubTree" {
                let s = cx.span(a.range_qname());
                cx.diags.push(
                    Diagnostic::at(
                        s,
                        format!("`ID` is not allowed on the compact element <{tag}>"),
                        "remove this attribute",
                    )
                    .with_help(format!("write <{tag} …/> or <Action ID=\"{tag}\" …/>")),
                );
                continue;
            }
        }
        node.attributes.push(Attribute {
            name: name.to_string(),
            value: a.value().to_string(),
            span: cx.span(a.range_qname()),
            value_span: cx.span(a.range_value()),
        });
    }
    for c in n.children().filter(Node::is_element) {
        if let Some(child) = parse_node(cx, c, depth + 1) {
            node.children.push(child);
        }
    }
    Some(node)
}

fn parse_models(cx: &mut Ctx, n: Node, out: &mut Vec<ModelDef>) {
    for m in n.children().filter(Node::is_element) {
        let span = cx.elem_span(m);
        let tag = m.tag_name().name();
        let Some(kind) = NodeKind::from_element(tag) else {
            let d = Diagnostic::at(
                span,
                format!("unexpected element <{tag}> in <TreeNodesModel>"),
                "not a model entry",
            )
            .suggest(
                tag,
                ["Action", "Condition", "Control", "Decorator", "SubTree"],
            );
            cx.diags.push(d);
            continue;
        };
        let Some(id) = m.attribute("ID") else {
            cx.error(
                span,
                format!("<{tag}> in <TreeNodesModel> needs an `ID`"),
                "no ID",
            );
            continue;
        };
        let mut ports = Vec::new();
        for p in m.children().filter(Node::is_element) {
            let pspan = cx.elem_span(p);
            let direction = match p.tag_name().name() {
                "input_port" => PortDirection::Input,
                "output_port" => PortDirection::Output,
                "inout_port" => PortDirection::InOut,
                "MetadataFields" => continue,
                other => {
                    let d = Diagnostic::at(
                        pspan,
                        format!("unexpected element <{other}> in a model entry"),
                        "not a port",
                    )
                    .suggest(other, ["input_port", "output_port", "inout_port"]);
                    cx.diags.push(d);
                    continue;
                }
            };
            let Some(name) = p.attribute("name") else {
                cx.error(pspan, "a port needs a `name`", "no name");
                continue;
            };
            let text: String = p.children().filter_map(|c| c.text()).collect();
            let text = text.trim();
            ports.push(PortModelDef {
                name: name.to_string(),
                direction,
                type_name: p.attribute("type").map(str::to_string),
                default: p.attribute("default").map(str::to_string),
                description: p
                    .attribute("description")
                    .map(str::to_string)
                    .or_else(|| (!text.is_empty()).then(|| text.to_string())),
                span: pspan,
            });
        }
        out.push(ModelDef {
            kind,
            id: id.to_string(),
            ports,
            span,
        });
    }
}

// ---------------------------------------------------------------------------------------
// Printing

/// `s` escaped for an attribute value in double quotes (whitespace other than spaces is
/// written as a character reference so it survives attribute-value normalization).
pub fn escape_attr(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' => out.push_str("&#9;"),
            c => out.push(c),
        }
    }
    out
}

/// `s` escaped for element text.
pub fn escape_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '\r' => out.push_str("&#13;"),
            c => out.push(c),
        }
    }
    out
}

/// Whether `s` is an XML element name this loader reads back as a compact node.
fn is_element_name(s: &str) -> bool {
    let mut chars = s.chars();
    let Some(first) = chars.next() else {
        return false;
    };
    (first.is_alphabetic() || first == '_')
        && chars.all(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | '.'))
        && !s.to_ascii_lowercase().starts_with("xml")
}

fn pad(out: &mut String, n: usize) {
    out.extend(std::iter::repeat_n(' ', n));
}

fn write_node(out: &mut String, n: &NodeDef, indent: usize) {
    use std::fmt::Write as _;
    pad(out, indent);
    // Compact `<Type …>` where the type is a plain element name; otherwise the explicit
    // `<Action ID="Type">` (the loader takes the type from `ID` and ignores the tag).
    let compact = is_element_name(&n.type_name) && !EXPLICIT.contains(&n.type_name.as_str());
    let tag = if compact {
        n.type_name.as_str()
    } else {
        "Action"
    };
    let _ = write!(out, "<{tag}");
    if !compact {
        let _ = write!(out, " ID=\"{}\"", escape_attr(&n.type_name));
    }
    if let Some(name) = &n.name {
        let _ = write!(out, " name=\"{}\"", escape_attr(name));
    }
    for a in &n.attributes {
        let _ = write!(out, " {}=\"{}\"", a.name, escape_attr(&a.value));
    }
    if n.children.is_empty() {
        out.push_str("/>\n");
        return;
    }
    out.push_str(">\n");
    for c in &n.children {
        write_node(out, c, indent + 2);
    }
    pad(out, indent);
    let _ = writeln!(out, "</{tag}>");
}

/// Prints a [`TreeDef`] as BehaviorTree.CPP v4 XML with compact node elements; [`parse`]
/// reads it back to an equal definition.
pub fn print(def: &TreeDef) -> String {
    use std::fmt::Write as _;
    let mut out =
        String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<root BTCPP_format=\"4\"");
    if let Some(m) = &def.main_tree {
        let _ = write!(out, " main_tree_to_execute=\"{}\"", escape_attr(m));
    }
    out.push_str(">\n");
    for i in &def.includes {
        let _ = writeln!(out, "  <include path=\"{}\"/>", escape_attr(&i.path));
    }
    for t in &def.trees {
        let _ = writeln!(out, "  <BehaviorTree ID=\"{}\">", escape_attr(&t.id));
        write_node(&mut out, &t.root, 4);
        out.push_str("  </BehaviorTree>\n");
    }
    if !def.models.is_empty() {
        out.push_str("  <TreeNodesModel>\n");
        write_models(&mut out, &def.models, 4);
        out.push_str("  </TreeNodesModel>\n");
    }
    out.push_str("</root>\n");
    out
}

/// Writes `<Action ID=…>`… model entries at `indent`.
pub(crate) fn write_models(out: &mut String, models: &[ModelDef], indent: usize) {
    use std::fmt::Write as _;
    for m in models {
        pad(out, indent);
        let _ = write!(out, "<{} ID=\"{}\"", m.kind.as_str(), escape_attr(&m.id));
        if m.ports.is_empty() {
            out.push_str("/>\n");
            continue;
        }
        out.push_str(">\n");
        for p in &m.ports {
            pad(out, indent + 2);
            let tag = match p.direction {
                PortDirection::Input => "input_port",
                PortDirection::Output => "output_port",
                PortDirection::InOut => "inout_port",
            };
            let _ = write!(out, "<{tag} name=\"{}\"", escape_attr(&p.name));
            if let Some(t) = &p.type_name {
                let _ = write!(out, " type=\"{}\"", escape_attr(t));
            }
            if let Some(d) = &p.default {
                let _ = write!(out, " default=\"{}\"", escape_attr(d));
            }
            match &p.description {
                // Groot2 and BehaviorTree.CPP put the description in the element's text.
                Some(d) if !d.is_empty() && d.trim() == d => {
                    let _ = writeln!(out, ">{}</{tag}>", escape_text(d));
                }
                Some(d) => {
                    let _ = writeln!(out, " description=\"{}\"/>", escape_attr(d));
                }
                None => out.push_str("/>\n"),
            }
        }
        pad(out, indent);
        let _ = writeln!(out, "</{}>", m.kind.as_str());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_str(text: &str) -> Result<TreeDef, Vec<Diagnostic>> {
        let mut sm = SourceMap::new();
        let f = sm.add_text("t.xml", None, text);
        parse(text, f, &sm)
    }

    #[test]
    fn parses_compact_and_explicit_nodes() {
        let t = parse_str(
            r#"<root BTCPP_format="4" main_tree_to_execute="Main">
                 <BehaviorTree ID="Main">
                   <Sequence name="serve">
                     <Action ID="AlwaysSuccess"/>
                     <SubTree ID="Sub" _autoremap="true"/>
                   </Sequence>
                 </BehaviorTree>
               </root>"#,
        )
        .unwrap();
        assert_eq!(t.main_tree.as_deref(), Some("Main"));
        let root = &t.trees[0].root;
        assert_eq!(root.type_name, "Sequence");
        assert_eq!(root.name.as_deref(), Some("serve"));
        assert_eq!(root.children[0].type_name, "AlwaysSuccess");
        assert_eq!(root.children[1].attr("ID").unwrap().value, "Sub");
        assert_eq!((root.span.line, root.span.col), (3, 20));
    }

    #[test]
    fn rejects_wrong_root_and_malformed_xml_with_positions() {
        let e = parse_str("<tree/>").unwrap_err();
        assert!(e[0].message.contains("<root>"));
        let e = parse_str("<root>\n  <BehaviorTree>\n</root>").unwrap_err();
        assert!(e[0].message.starts_with("malformed XML"));
        assert_eq!(e[0].span.unwrap().line, 3);
    }

    #[test]
    fn single_tree_without_id_is_named() {
        let t = parse_str("<root><BehaviorTree><AlwaysSuccess/></BehaviorTree></root>").unwrap();
        assert_eq!(t.trees[0].id, "BehaviorTree_0");
    }

    #[test]
    fn reads_models() {
        let t = parse_str(
            r#"<root><TreeNodesModel>
                 <SubTree ID="Sub"><input_port name="in" default="42">the input</input_port></SubTree>
               </TreeNodesModel></root>"#,
        )
        .unwrap();
        let m = &t.models[0];
        assert_eq!((m.kind, m.id.as_str()), (NodeKind::SubTree, "Sub"));
        assert_eq!(m.ports[0].default.as_deref(), Some("42"));
        assert_eq!(m.ports[0].description.as_deref(), Some("the input"));
        assert_eq!(parse_str(&print(&t)).unwrap(), t);
    }

    #[test]
    fn prints_and_reads_back_equal() {
        let t = parse_str(
            r#"<root BTCPP_format="4" main_tree_to_execute="Main">
                 <include path="a &amp; b.xml"/>
                 <BehaviorTree ID="Main">
                   <Sequence name="a&#10;b">
                     <Action ID="Action" x="&lt;&quot;&#9;"/>
                     <SubTree ID="Sub" _autoremap="true"/>
                   </Sequence>
                 </BehaviorTree>
               </root>"#,
        )
        .unwrap();
        let printed = print(&t);
        assert_eq!(parse_str(&printed).unwrap(), t, "{printed}");
        assert!(printed.contains("<SubTree ID=\"Sub\" _autoremap=\"true\"/>"));
    }
}
