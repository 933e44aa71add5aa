//! The tokenizer: a byte-for-byte port of BehaviorTree.CPP 4.10's `src/script_tokenizer.cpp`.
//!
//! Malformed numbers (`3foo`, `65.`, `0x`, `3e+`) and unterminated strings become
//! [`TokenKind::Invalid`] tokens; the parser reports them when it meets them as an operand.

/// What a token is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum TokenKind {
    /// A name (`x`, `@root_key`, `RED`).
    Identifier,
    /// A decimal or hexadecimal integer literal.
    Integer,
    /// A real literal (`3.14`, `3e-2`).
    Real,
    /// A single-quoted string; the token text is the content without the quotes.
    String,
    /// `true` or `false`.
    Boolean,
    /// `+`
    Plus,
    /// `-`
    Minus,
    /// `*`
    Star,
    /// `/`
    Slash,
    /// `..`
    DotDot,
    /// `&`
    Ampersand,
    /// `|`
    Pipe,
    /// `^`
    Caret,
    /// `~`
    Tilde,
    /// `!`
    Bang,
    /// `&&`
    AmpAmp,
    /// `||`
    PipePipe,
    /// `==`
    EqualEqual,
    /// `!=`
    BangEqual,
    /// `<`
    Less,
    /// `>`
    Greater,
    /// `<=`
    LessEqual,
    /// `>=`
    GreaterEqual,
    /// `:=`
    ColonEqual,
    /// `=`
    Equal,
    /// `+=`
    PlusEqual,
    /// `-=`
    MinusEqual,
    /// `*=`
    StarEqual,
    /// `/=`
    SlashEqual,
    /// `?`
    Question,
    /// `:`
    Colon,
    /// `(`
    LeftParen,
    /// `)`
    RightParen,
    /// `;`
    Semicolon,
    /// A malformed number, an unterminated string or a character outside the language.
    Invalid,
    /// The end of the source (always the last token).
    EndOfInput,
}

/// One token: its kind, its text (string content without quotes) and where it lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Token<'src> {
    /// What the token is.
    pub kind: TokenKind,
    /// The token's text (for strings: the content between the quotes).
    pub text: &'src str,
    /// Byte offset of the token's first character in the source.
    pub offset: usize,
    /// Length in bytes of the token in the source (quotes included for strings).
    pub len: usize,
}

fn is_ident_start(c: u8) -> bool {
    c.is_ascii_alphabetic() || c == b'_' || c == b'@'
}

fn is_ident_char(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

/// Skips what follows a malformed number (identifier characters and dots).
fn skip_trailing_garbage(bytes: &[u8], i: &mut usize) {
    while *i < bytes.len() && (is_ident_char(bytes[*i]) || bytes[*i] == b'.') {
        *i += 1;
    }
}

/// How a number literal scanned.
#[derive(Default)]
struct NumberScan {
    is_real: bool,
    malformed: bool,
}

fn scan_hex(bytes: &[u8], i: &mut usize) -> NumberScan {
    let mut scan = NumberScan::default();
    *i += 2; // "0x" / "0X"
    if *i >= bytes.len() || !bytes[*i].is_ascii_hexdigit() {
        scan.malformed = true;
    } else {
        while *i < bytes.len() && bytes[*i].is_ascii_hexdigit() {
            *i += 1;
        }
    }
    if *i < bytes.len() && (bytes[*i] == b'.' || is_ident_char(bytes[*i])) {
        scan.malformed = true;
        skip_trailing_garbage(bytes, i);
    }
    scan
}

fn scan_decimal(bytes: &[u8], i: &mut usize) -> NumberScan {
    let mut scan = NumberScan::default();
    let len = bytes.len();
    while *i < len && bytes[*i].is_ascii_digit() {
        *i += 1;
    }
    if *i < len && bytes[*i] == b'.' {
        if *i + 1 < len && bytes[*i + 1] == b'.' {
            // "65..": Integer("65") followed by DotDot.
        } else if *i + 1 < len && bytes[*i + 1].is_ascii_digit() {
            scan.is_real = true;
            *i += 1;
            while *i < len && bytes[*i].is_ascii_digit() {
                *i += 1;
            }
        } else {
            // "65." or "65.x": incomplete real.
            scan.malformed = true;
            *i += 1;
            skip_trailing_garbage(bytes, i);
        }
    }
    if !scan.malformed && *i < len && (bytes[*i] == b'e' || bytes[*i] == b'E') {
        scan.is_real = true;
        *i += 1;
        if *i < len && (bytes[*i] == b'+' || bytes[*i] == b'-') {
            *i += 1;
        }
        if *i >= len || !bytes[*i].is_ascii_digit() {
            scan.malformed = true;
        } else {
            while *i < len && bytes[*i].is_ascii_digit() {
                *i += 1;
            }
        }
    }
    // Trailing letters ("3foo", "65.43foo").
    if !scan.malformed && *i < len && is_ident_start(bytes[*i]) {
        scan.malformed = true;
        while *i < len && is_ident_char(bytes[*i]) {
            *i += 1;
        }
    }
    scan
}

fn two_char_operator(c: u8, next: u8) -> Option<TokenKind> {
    Some(match (c, next) {
        (b'.', b'.') => TokenKind::DotDot,
        (b'&', b'&') => TokenKind::AmpAmp,
        (b'|', b'|') => TokenKind::PipePipe,
        (b'=', b'=') => TokenKind::EqualEqual,
        (b'!', b'=') => TokenKind::BangEqual,
        (b'<', b'=') => TokenKind::LessEqual,
        (b'>', b'=') => TokenKind::GreaterEqual,
        (b':', b'=') => TokenKind::ColonEqual,
        (b'+', b'=') => TokenKind::PlusEqual,
        (b'-', b'=') => TokenKind::MinusEqual,
        (b'*', b'=') => TokenKind::StarEqual,
        (b'/', b'=') => TokenKind::SlashEqual,
        _ => return None,
    })
}

fn one_char_operator(c: u8) -> TokenKind {
    match c {
        b'+' => TokenKind::Plus,
        b'-' => TokenKind::Minus,
        b'*' => TokenKind::Star,
        b'/' => TokenKind::Slash,
        b'&' => TokenKind::Ampersand,
        b'|' => TokenKind::Pipe,
        b'^' => TokenKind::Caret,
        b'~' => TokenKind::Tilde,
        b'!' => TokenKind::Bang,
        b'<' => TokenKind::Less,
        b'>' => TokenKind::Greater,
        b'=' => TokenKind::Equal,
        b'?' => TokenKind::Question,
        b':' => TokenKind::Colon,
        b'(' => TokenKind::LeftParen,
        b')' => TokenKind::RightParen,
        b';' => TokenKind::Semicolon,
        _ => TokenKind::Invalid,
    }
}

/// The text `source[start..end]`, widened to whole characters (BT.CPP works on bytes;
/// a token that would split a UTF-8 character takes the whole character instead).
fn text_at(source: &str, start: usize, mut end: usize) -> (&str, usize) {
    while end < source.len() && !source.is_char_boundary(end) {
        end += 1;
    }
    (source.get(start..end).unwrap_or(""), end)
}

/// Splits `source` into tokens, ending with [`TokenKind::EndOfInput`].
pub(crate) fn tokenize(source: &str) -> Vec<Token<'_>> {
    let bytes = source.as_bytes();
    let len = bytes.len();
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < len {
        let c = bytes[i];
        if matches!(c, b' ' | b'\t' | b'\n' | b'\r') {
            i += 1;
            continue;
        }
        let start = i;
        if c == b'\'' {
            i += 1;
            while i < len && bytes[i] != b'\'' {
                i += 1;
            }
            if i < len {
                let text = source.get(start + 1..i).unwrap_or("");
                i += 1;
                tokens.push(Token {
                    kind: TokenKind::String,
                    text,
                    offset: start,
                    len: i - start,
                });
            } else {
                tokens.push(Token {
                    kind: TokenKind::Invalid,
                    text: source.get(start..).unwrap_or(""),
                    offset: start,
                    len: i - start,
                });
            }
            continue;
        }
        if c.is_ascii_digit() {
            let is_hex = c == b'0' && i + 1 < len && (bytes[i + 1] == b'x' || bytes[i + 1] == b'X');
            let scan = if is_hex {
                scan_hex(bytes, &mut i)
            } else {
                scan_decimal(bytes, &mut i)
            };
            let kind = if scan.malformed {
                TokenKind::Invalid
            } else if scan.is_real {
                TokenKind::Real
            } else {
                TokenKind::Integer
            };
            tokens.push(Token {
                kind,
                text: source.get(start..i).unwrap_or(""),
                offset: start,
                len: i - start,
            });
            continue;
        }
        if is_ident_start(c) {
            i += 1;
            while i < len && is_ident_char(bytes[i]) {
                i += 1;
            }
            let text = source.get(start..i).unwrap_or("");
            let kind = if text == "true" || text == "false" {
                TokenKind::Boolean
            } else {
                TokenKind::Identifier
            };
            tokens.push(Token {
                kind,
                text,
                offset: start,
                len: i - start,
            });
            continue;
        }
        if i + 1 < len
            && let Some(kind) = two_char_operator(c, bytes[i + 1])
        {
            tokens.push(Token {
                kind,
                text: source.get(start..start + 2).unwrap_or(""),
                offset: start,
                len: 2,
            });
            i += 2;
            continue;
        }
        let (text, end) = text_at(source, start, start + 1);
        tokens.push(Token {
            kind: one_char_operator(c),
            text,
            offset: start,
            len: end - start,
        });
        i = end;
    }
    tokens.push(Token {
        kind: TokenKind::EndOfInput,
        text: "",
        offset: len,
        len: 0,
    });
    tokens
}
