//! The tree definition: one in-memory model that every format parses into and prints from.
//!
//! Every node keeps its source [`Span`]. Two definitions are equal when they are equal
//! ignoring spans, comments, whitespace and attribute order.

use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Identifies a source file in a [`SourceMap`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct FileId(pub u32);

/// A source file's name and text, with a line index for positions.
#[derive(Debug, Clone)]
pub struct SourceFile {
    /// The path as given by the user (or a label such as `<case retry>`).
    pub name: String,
    /// The file's directory, for resolving includes; `None` for in-memory text.
    pub dir: Option<PathBuf>,
    /// The full text.
    pub text: Arc<str>,
    line_starts: Vec<usize>,
    /// For text that is not all ASCII: the number of characters before every
    /// [`CHAR_MARK_STEP`]-th byte, so that a column is found in constant time however long
    /// the line (a one-line file of 100k nodes would otherwise cost a scan per node).
    char_marks: Vec<usize>,
}

/// The byte distance between two entries of [`SourceFile`]'s character index.
const CHAR_MARK_STEP: usize = 256;

/// Characters in `bytes`, counted as the bytes that do not continue a UTF-8 sequence.
fn count_chars(bytes: &[u8]) -> usize {
    bytes.iter().filter(|b| (**b & 0xC0) != 0x80).count()
}

impl SourceFile {
    fn new(name: String, dir: Option<PathBuf>, text: Arc<str>) -> Self {
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        let char_marks = if text.is_ascii() {
            Vec::new()
        } else {
            let mut marks = Vec::with_capacity(text.len() / CHAR_MARK_STEP + 1);
            let mut total = 0;
            for chunk in text.as_bytes().chunks(CHAR_MARK_STEP) {
                marks.push(total);
                total += count_chars(chunk);
            }
            marks.push(total);
            marks
        };
        SourceFile {
            name,
            dir,
            text,
            line_starts,
            char_marks,
        }
    }

    /// The number of characters before byte `offset` (≤ the text's length).
    fn chars_before(&self, offset: usize) -> usize {
        if self.char_marks.is_empty() {
            return offset;
        }
        let k = offset / CHAR_MARK_STEP;
        let base = self.char_marks.get(k).copied().unwrap_or(0);
        base + count_chars(
            self.text
                .as_bytes()
                .get(k * CHAR_MARK_STEP..offset)
                .unwrap_or(&[]),
        )
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub fn line_col(&self, offset: usize) -> (u32, u32) {
        let offset = offset.min(self.text.len());
        let line = match self.line_starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i - 1,
        };
        let start = self.line_starts[line];
        let col = self.chars_before(offset) - self.chars_before(start);
        (line as u32 + 1, col as u32 + 1)
    }

    /// The 0-based line holding byte `offset`, and that line's byte range (without its
    /// line break).
    pub fn line_bounds(&self, offset: usize) -> (usize, std::ops::Range<usize>) {
        let offset = offset.min(self.text.len());
        let line = match self.line_starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i - 1,
        };
        (line, self.bounds_of_line(line))
    }

    /// The byte range of 0-based line `line` (without its line break); empty past the end.
    pub fn bounds_of_line(&self, line: usize) -> std::ops::Range<usize> {
        let Some(&start) = self.line_starts.get(line) else {
            return self.text.len()..self.text.len();
        };
        let end = self
            .line_starts
            .get(line + 1)
            .map_or(self.text.len(), |next| next - 1);
        let end = if self.text.as_bytes().get(end.wrapping_sub(1)) == Some(&b'\r') && end > start {
            end - 1
        } else {
            end
        };
        start..end.max(start)
    }

    /// The number of lines.
    pub fn line_count(&self) -> usize {
        self.line_starts.len()
    }

    /// The byte offset of a 1-based line and column.
    pub fn offset_of(&self, line: u32, col: u32) -> usize {
        let li = (line.max(1) - 1) as usize;
        let Some(&start) = self.line_starts.get(li) else {
            return self.text.len();
        };
        let rest = &self.text[start..];
        let skip = (col.max(1) - 1) as usize;
        start
            + rest
                .char_indices()
                .nth(skip)
                .map(|(i, _)| i)
                .unwrap_or(rest.len())
    }
}

/// Every source file a load read, so diagnostics can show snippets.
#[derive(Debug, Clone, Default)]
pub struct SourceMap {
    files: Vec<SourceFile>,
}

impl SourceMap {
    /// An empty map.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a file read from `path`.
    pub fn add_file(&mut self, path: &Path, text: impl Into<Arc<str>>) -> FileId {
        let dir = path.parent().map(Path::to_path_buf);
        self.push(SourceFile::new(
            path.display().to_string(),
            dir,
            text.into(),
        ))
    }

    /// Adds in-memory text under a display name, resolving includes against `dir`.
    pub fn add_text(
        &mut self,
        name: impl Into<String>,
        dir: Option<PathBuf>,
        text: impl Into<Arc<str>>,
    ) -> FileId {
        self.push(SourceFile::new(name.into(), dir, text.into()))
    }

    fn push(&mut self, f: SourceFile) -> FileId {
        self.files.push(f);
        FileId((self.files.len() - 1) as u32)
    }

    /// The file with this id.
    pub fn get(&self, id: FileId) -> Option<&SourceFile> {
        self.files.get(id.0 as usize)
    }

    /// All files, in load order.
    pub fn files(&self) -> impl Iterator<Item = (FileId, &SourceFile)> {
        self.files
            .iter()
            .enumerate()
            .map(|(i, f)| (FileId(i as u32), f))
    }

    /// The span of a byte range in a file, with its line and column.
    pub fn span(&self, file: FileId, start: usize, end: usize) -> Span {
        let (line, col) = self.get(file).map(|f| f.line_col(start)).unwrap_or((1, 1));
        Span {
            file,
            start: start as u32,
            end: end.max(start) as u32,
            line,
            col,
        }
    }
}

/// Where something was written: a file, a byte range and the 1-based line and column of its
/// start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Span {
    /// The source file.
    pub file: FileId,
    /// Byte offset of the start.
    pub start: u32,
    /// Byte offset one past the end.
    pub end: u32,
    /// 1-based line.
    pub line: u32,
    /// 1-based column, in characters.
    pub col: u32,
}

/// One attribute of a node: a port value, a pre/post-condition script, `_autoremap`, …
#[derive(Debug, Clone)]
pub struct Attribute {
    /// The attribute name.
    pub name: String,
    /// The attribute value as written.
    pub value: String,
    /// The name's span.
    pub span: Span,
    /// The value's span (without quotes).
    pub value_span: Span,
}

/// One node of a tree: its type, optional instance name, attributes and children.
#[derive(Debug, Clone)]
pub struct NodeDef {
    /// The registered node type (`Sequence`, `SubTree`, `DmpSkill`, …).
    pub type_name: String,
    /// The instance name (`name="…"`), if given.
    pub name: Option<String>,
    /// Every other attribute, in source order.
    pub attributes: Vec<Attribute>,
    /// Child nodes, in order.
    pub children: Vec<NodeDef>,
    /// The element's span (its start tag).
    pub span: Span,
}

impl NodeDef {
    /// A node of `type_name` with no attributes or children (spans are zero).
    pub fn new(type_name: impl Into<String>) -> Self {
        NodeDef {
            type_name: type_name.into(),
            name: None,
            attributes: Vec::new(),
            children: Vec::new(),
            span: Span::default(),
        }
    }

    /// Adds an attribute (builder style).
    pub fn with_attr(mut self, name: impl Into<String>, value: impl Into<String>) -> Self {
        self.attributes.push(Attribute {
            name: name.into(),
            value: value.into(),
            span: Span::default(),
            value_span: Span::default(),
        });
        self
    }

    /// Adds a child (builder style).
    pub fn with_child(mut self, child: NodeDef) -> Self {
        self.children.push(child);
        self
    }

    /// Sets the instance name (builder style).
    pub fn named(mut self, name: impl Into<String>) -> Self {
        self.name = Some(name.into());
        self
    }

    /// The attribute called `name`.
    pub fn attr(&self, name: &str) -> Option<&Attribute> {
        self.attributes.iter().find(|a| a.name == name)
    }

    /// The name shown for this node: its instance name, else its type.
    pub fn display_name(&self) -> &str {
        self.name.as_deref().unwrap_or(&self.type_name)
    }

    /// The number of nodes in this subtree, itself included.
    pub fn count(&self) -> usize {
        1 + self.children.iter().map(NodeDef::count).sum::<usize>()
    }

    fn sorted_attrs(&self) -> Vec<(&str, &str)> {
        let mut v: Vec<_> = self
            .attributes
            .iter()
            .map(|a| (a.name.as_str(), a.value.as_str()))
            .collect();
        v.sort_unstable();
        v
    }
}

impl PartialEq for NodeDef {
    /// Equal ignoring spans and attribute order.
    fn eq(&self, other: &Self) -> bool {
        self.type_name == other.type_name
            && self.name == other.name
            && self.sorted_attrs() == other.sorted_attrs()
            && self.children == other.children
    }
}

/// One `<BehaviorTree ID="…">`.
#[derive(Debug, Clone)]
pub struct BehaviorTreeDef {
    /// The tree's ID.
    pub id: String,
    /// Its single root node.
    pub root: NodeDef,
    /// The `<BehaviorTree>` element's span.
    pub span: Span,
}

impl PartialEq for BehaviorTreeDef {
    fn eq(&self, other: &Self) -> bool {
        self.id == other.id && self.root == other.root
    }
}

/// `<include path="…"/>`.
#[derive(Debug, Clone)]
pub struct IncludeDef {
    /// The path as written, relative to the including file.
    pub path: String,
    /// The element's span.
    pub span: Span,
}

impl PartialEq for IncludeDef {
    fn eq(&self, other: &Self) -> bool {
        self.path == other.path
    }
}

/// The kind of a node in a `<TreeNodesModel>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NodeKind {
    /// A leaf that acts.
    Action,
    /// A leaf that checks.
    Condition,
    /// A node with one or more children.
    Control,
    /// A node with exactly one child.
    Decorator,
    /// A reference to another tree.
    SubTree,
}

impl NodeKind {
    /// The XML element name (`Action`, `Condition`, …).
    pub fn as_str(self) -> &'static str {
        match self {
            NodeKind::Action => "Action",
            NodeKind::Condition => "Condition",
            NodeKind::Control => "Control",
            NodeKind::Decorator => "Decorator",
            NodeKind::SubTree => "SubTree",
        }
    }

    /// The kind named by an XML element, if any.
    pub fn from_element(name: &str) -> Option<Self> {
        Some(match name {
            "Action" => NodeKind::Action,
            "Condition" => NodeKind::Condition,
            "Control" => NodeKind::Control,
            "Decorator" => NodeKind::Decorator,
            "SubTree" => NodeKind::SubTree,
            _ => return None,
        })
    }
}

/// One port of a model entry.
#[derive(Debug, Clone)]
pub struct PortModelDef {
    /// The port name.
    pub name: String,
    /// `input`, `output` or `inout`.
    pub direction: crate::port::PortDirection,
    /// The declared type name, if any.
    pub type_name: Option<String>,
    /// The default literal, if any.
    pub default: Option<String>,
    /// The description text.
    pub description: Option<String>,
    /// The element's span.
    pub span: Span,
}

impl PartialEq for PortModelDef {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
            && self.direction == other.direction
            && self.type_name == other.type_name
            && self.default == other.default
            && self.description == other.description
    }
}

/// One entry of a `<TreeNodesModel>`: editor metadata, and the port model of SubTrees.
#[derive(Debug, Clone)]
pub struct ModelDef {
    /// The node kind.
    pub kind: NodeKind,
    /// The node type or tree ID.
    pub id: String,
    /// Its ports.
    pub ports: Vec<PortModelDef>,
    /// The element's span.
    pub span: Span,
}

impl PartialEq for ModelDef {
    fn eq(&self, other: &Self) -> bool {
        self.kind == other.kind && self.id == other.id && self.ports == other.ports
    }
}

/// One tree file: its trees, includes and models.
#[derive(Debug, Clone, Default)]
pub struct TreeDef {
    /// `main_tree_to_execute`.
    pub main_tree: Option<String>,
    /// `BTCPP_format` as written (`"4"`), if present.
    pub format: Option<String>,
    /// `<include>` elements, in order.
    pub includes: Vec<IncludeDef>,
    /// `<BehaviorTree>` elements, in order.
    pub trees: Vec<BehaviorTreeDef>,
    /// `<TreeNodesModel>` entries.
    pub models: Vec<ModelDef>,
    /// The file this definition was read from.
    pub file: FileId,
}

impl PartialEq for TreeDef {
    fn eq(&self, other: &Self) -> bool {
        self.main_tree == other.main_tree
            && self.includes == other.includes
            && self.trees == other.trees
            && self.models == other.models
    }
}

impl TreeDef {
    /// The tree with this ID.
    pub fn tree(&self, id: &str) -> Option<&BehaviorTreeDef> {
        self.trees.iter().find(|t| t.id == id)
    }
}

/// A tree file with everything it includes, ready to validate and build.
#[derive(Debug, Clone, Default)]
pub struct TreeSet {
    /// The file that was opened, then its includes in load order.
    pub docs: Vec<TreeDef>,
    /// The text of every file read.
    pub sources: SourceMap,
}

impl TreeSet {
    /// The main document (the file that was opened).
    pub fn main_doc(&self) -> Option<&TreeDef> {
        self.docs.first()
    }

    /// Every tree of every document, with its document.
    pub fn all_trees(&self) -> impl Iterator<Item = (&TreeDef, &BehaviorTreeDef)> {
        self.docs
            .iter()
            .flat_map(|d| d.trees.iter().map(move |t| (d, t)))
    }

    /// The tree with this ID in any document (the first definition wins).
    pub fn tree(&self, id: &str) -> Option<&BehaviorTreeDef> {
        self.all_trees().map(|(_, t)| t).find(|t| t.id == id)
    }

    /// Every model entry of every document.
    pub fn models(&self) -> impl Iterator<Item = &ModelDef> {
        self.docs.iter().flat_map(|d| d.models.iter())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column_are_one_based_characters() {
        let mut sm = SourceMap::new();
        let id = sm.add_text("t", None, "ab\n\u{e9}cd\n");
        let f = sm.get(id).unwrap();
        assert_eq!(f.line_col(0), (1, 1));
        assert_eq!(f.line_col(3), (2, 1));
        assert_eq!(f.line_col(6), (2, 3)); // é is two bytes
        assert_eq!(f.offset_of(2, 3), 6);
    }

    #[test]
    fn equality_ignores_spans_and_attribute_order() {
        let a = NodeDef::new("X").with_attr("a", "1").with_attr("b", "2");
        let mut b = NodeDef::new("X").with_attr("b", "2").with_attr("a", "1");
        b.span.line = 9;
        assert_eq!(a, b);
        assert_ne!(a, NodeDef::new("X").with_attr("a", "1"));
    }
}
