//! PLY (Stanford polygon format): ASCII, binary little-endian and binary big-endian.
//!
//! The `vertex` element's `x`, `y`, `z` properties (any numeric type) give positions and the
//! `face` element's list property `vertex_indices` (or `vertex_index`, or its only list) gives
//! polygons; every other property and element is read past and dropped.

use std::path::Path;

use crate::error::Result;

use super::{TriangleMesh, at_path, parse_error, push_fan, read_bytes};

/// Reads a PLY file (see [`parse_ply`]).
pub fn read_ply(path: impl AsRef<Path>) -> Result<TriangleMesh> {
    let path = path.as_ref();
    at_path(path, parse_ply(&read_bytes(path)?))
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Format {
    Ascii,
    BinaryLittleEndian,
    BinaryBigEndian,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum ScalarType {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl ScalarType {
    fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "char" | "int8" => Self::I8,
            "uchar" | "uint8" => Self::U8,
            "short" | "int16" => Self::I16,
            "ushort" | "uint16" => Self::U16,
            "int" | "int32" => Self::I32,
            "uint" | "uint32" => Self::U32,
            "float" | "float32" => Self::F32,
            "double" | "float64" => Self::F64,
            _ => return None,
        })
    }

    /// The type's name in the PLY header.
    fn name(self) -> &'static str {
        match self {
            Self::I8 => "char",
            Self::U8 => "uchar",
            Self::I16 => "short",
            Self::U16 => "ushort",
            Self::I32 => "int",
            Self::U32 => "uint",
            Self::F32 => "float",
            Self::F64 => "double",
        }
    }

    /// The least and greatest value of an integer type (`None` for floats).
    fn integer_range(self) -> Option<(f64, f64)> {
        match self {
            Self::I8 => Some((i8::MIN.into(), i8::MAX.into())),
            Self::U8 => Some((0.0, u8::MAX.into())),
            Self::I16 => Some((i16::MIN.into(), i16::MAX.into())),
            Self::U16 => Some((0.0, u16::MAX.into())),
            Self::I32 => Some((i32::MIN.into(), i32::MAX.into())),
            Self::U32 => Some((0.0, u32::MAX.into())),
            Self::F32 | Self::F64 => None,
        }
    }

    fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::F64 => 8,
        }
    }
}

#[derive(Debug, Clone)]
enum Property {
    Scalar { name: String, ty: ScalarType },
    List { name: String, count: ScalarType, item: ScalarType },
}

#[derive(Debug, Clone)]
struct Element {
    name: String,
    count: usize,
    properties: Vec<Property>,
}

struct Header {
    format: Format,
    elements: Vec<Element>,
    body_start: usize,
}

fn parse_header(bytes: &[u8]) -> Result<Header> {
    // A leading UTF-8 byte order mark is skipped.
    let mut offset = if bytes.starts_with(b"\xef\xbb\xbf") { 3 } else { 0 };
    // Header lines end as the first does: in `\n` (a `\r` before it dropped) or, from old Mac
    // writers, in `\r` alone. (Fixed by the first line, so that a binary body starting with
    // byte 10 after `end_header\r` is not taken for the rest of a `\r\n`.)
    let first_break = bytes[offset..].iter().position(|&b| b == b'\n' || b == b'\r').map(|p| offset + p);
    let cr_only = first_break.is_some_and(|p| bytes[p] == b'\r' && bytes.get(p + 1) != Some(&b'\n'));
    let terminator = if cr_only { b'\r' } else { b'\n' };
    let next_line = |offset: &mut usize| -> Option<String> {
        if *offset >= bytes.len() {
            return None;
        }
        let end = bytes[*offset..].iter().position(|&b| b == terminator).map_or(bytes.len(), |p| *offset + p);
        let line = String::from_utf8_lossy(&bytes[*offset..end]).trim_end_matches('\r').to_owned();
        *offset = (end + 1).min(bytes.len());
        Some(line)
    };
    if next_line(&mut offset).as_deref().map(str::trim) != Some("ply") {
        return Err(parse_error("not a PLY file: the first line must be 'ply'"));
    }
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut line_number = 1;
    loop {
        line_number += 1;
        let line = next_line(&mut offset).ok_or_else(|| parse_error("the header has no 'end_header' line"))?;
        let tokens: Vec<&str> = line.split_whitespace().collect();
        // Shown escaped and cut short: a header line run into binary data is not text.
        let shown: String = line.chars().take(60).flat_map(char::escape_debug).collect();
        let more = if line.chars().count() > 60 { "..." } else { "" };
        let bad = |what: &str| parse_error(format!("header line {line_number} '{shown}{more}': {what}"));
        match tokens.first().copied() {
            Some("format") => {
                format = Some(match tokens.get(1).copied() {
                    Some("ascii") => Format::Ascii,
                    Some("binary_little_endian") => Format::BinaryLittleEndian,
                    Some("binary_big_endian") => Format::BinaryBigEndian,
                    _ => return Err(bad("unknown format (ascii, binary_little_endian or binary_big_endian)")),
                });
            }
            Some("element") => {
                let (Some(name), Some(count)) = (tokens.get(1), tokens.get(2).and_then(|c| c.parse::<usize>().ok()))
                else {
                    return Err(bad("expected 'element <name> <count>'"));
                };
                elements.push(Element { name: name.to_string(), count, properties: Vec::new() });
            }
            Some("property") => {
                let element = elements.last_mut().ok_or_else(|| bad("a property before any element"))?;
                let property = if tokens.get(1) == Some(&"list") {
                    match (
                        tokens.get(2).and_then(|t| ScalarType::parse(t)),
                        tokens.get(3).and_then(|t| ScalarType::parse(t)),
                        tokens.get(4),
                    ) {
                        (Some(count), Some(item), Some(name)) => Property::List { name: name.to_string(), count, item },
                        _ => return Err(bad("expected 'property list <count type> <item type> <name>'")),
                    }
                } else {
                    match (tokens.get(1).and_then(|t| ScalarType::parse(t)), tokens.get(2)) {
                        (Some(ty), Some(name)) => Property::Scalar { name: name.to_string(), ty },
                        _ => return Err(bad("expected 'property <type> <name>' with a known type")),
                    }
                };
                element.properties.push(property);
            }
            Some("end_header") => break,
            Some("comment") | Some("obj_info") | None => {}
            Some(_) => return Err(bad("unknown header keyword")),
        }
    }
    let format = format.ok_or_else(|| parse_error("the header has no 'format' line"))?;
    Ok(Header { format, elements, body_start: offset })
}

/// A cursor over the body that yields numbers in the file's encoding.
struct Body<'a> {
    bytes: &'a [u8],
    position: usize,
    format: Format,
}

impl Body<'_> {
    fn read(&mut self, ty: ScalarType) -> Result<f64> {
        if self.format == Format::Ascii {
            return self.read_ascii(ty);
        }
        let size = ty.size();
        let raw = self
            .bytes
            .get(self.position..self.position + size)
            .ok_or_else(|| parse_error("the file ends before its data does (truncated?)"))?;
        self.position += size;
        let mut buffer = [0u8; 8];
        buffer[..size].copy_from_slice(raw);
        if self.format == Format::BinaryBigEndian {
            buffer[..size].reverse();
        }
        let b = buffer;
        Ok(match ty {
            ScalarType::I8 => f64::from(b[0] as i8),
            ScalarType::U8 => f64::from(b[0]),
            ScalarType::I16 => f64::from(i16::from_le_bytes([b[0], b[1]])),
            ScalarType::U16 => f64::from(u16::from_le_bytes([b[0], b[1]])),
            ScalarType::I32 => f64::from(i32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            ScalarType::U32 => f64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            ScalarType::F32 => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            ScalarType::F64 => f64::from_le_bytes(b),
        })
    }

    fn read_ascii(&mut self, ty: ScalarType) -> Result<f64> {
        let rest = &self.bytes[self.position..];
        let start = rest
            .iter()
            .position(|b| !b.is_ascii_whitespace())
            .ok_or_else(|| parse_error("the file ends before its data does (truncated?)"))?;
        let length = rest[start..].iter().position(|b| b.is_ascii_whitespace()).unwrap_or(rest.len() - start);
        let token = &rest[start..start + length];
        self.position += start + length;
        let text = String::from_utf8_lossy(token);
        let value: f64 = text.parse().map_err(|_| parse_error(format!("'{text}' in the data is not a number")))?;
        match ty.integer_range() {
            Some((least, greatest)) if !(value.fract() == 0.0 && least <= value && value <= greatest) => {
                Err(parse_error(format!("'{text}' in the data is not a value of its declared type {}", ty.name())))
            }
            _ => Ok(value),
        }
    }

    /// Ends one element's row: in ASCII the row must end its line (a row may span lines, but
    /// values left on its last line mean the header and the data disagree).
    fn end_row(&mut self, what: &dyn Fn() -> String) -> Result<()> {
        if self.format != Format::Ascii {
            return Ok(());
        }
        let rest = &self.bytes[self.position..];
        let blanks = rest.iter().position(|&b| b != b' ' && b != b'\t').unwrap_or(rest.len());
        match rest.get(blanks) {
            None | Some(b'\n' | b'\r') => Ok(()),
            Some(_) => Err(parse_error(format!("{}: its line has more values than the header declares", what()))),
        }
    }

    /// Fails if data is left after every element the header declares (only whitespace, such
    /// as a final newline, may follow).
    fn check_end(&self) -> Result<()> {
        let rest = &self.bytes[self.position..];
        if rest.iter().all(u8::is_ascii_whitespace) {
            return Ok(());
        }
        Err(parse_error(format!(
            "{} bytes of data follow the elements the header declares (is a count in the header too small?)",
            rest.len()
        )))
    }

    fn read_index(&mut self, ty: ScalarType, what: &dyn Fn() -> String) -> Result<usize> {
        let value = self.read(ty)?;
        if value >= 0.0 && value.fract() == 0.0 && value < 1e15 {
            Ok(value as usize)
        } else {
            Err(parse_error(format!("{}: {value} is not a valid index or count", what())))
        }
    }

    /// Reads the next value if it is -1 (the end of a triangle strip); else leaves it.
    fn read_minus_one(&mut self, ty: ScalarType) -> Result<bool> {
        let start = self.position;
        let minus_one = ty.integer_range().is_some_and(|(least, _)| least < 0.0) && self.read(ty)? == -1.0;
        if !minus_one {
            self.position = start;
        }
        Ok(minus_one)
    }

    fn remaining(&self) -> usize {
        self.bytes.len() - self.position
    }
}

/// Parses PLY bytes (ASCII or binary of either byte order) into positions and fan-triangulated
/// faces (from the `face` element, or the triangle strips of a `tristrips` element); fails
/// with an error naming the problem on a malformed, truncated or inconsistent file.
pub fn parse_ply(bytes: &[u8]) -> Result<TriangleMesh> {
    let header = parse_header(bytes)?;
    let mut body = Body { bytes, position: header.body_start, format: header.format };
    let mut mesh = TriangleMesh::default();
    let mut seen_vertices = false;
    // Per face (or strip) element row read before the vertices: its largest index, checked
    // once the vertices are known.
    let mut unchecked: Vec<(String, usize)> = Vec::new();
    let mut polygon = Vec::new();
    // The elements whose index lists become triangles.
    let holds_faces = |element: &Element| element.name == "face" || element.name == "tristrips";
    let has_faces = header.elements.iter().any(holds_faces);
    for element in &header.elements {
        // Bound allocations by the data actually present, not by a count a broken header claims.
        let reserve = element.count.min(body.remaining());
        let indices = if holds_faces(element) { Some(index_list(element)?) } else { None };
        if element.name == "vertex" {
            seen_vertices = true;
            let position_of = |axis: &str| {
                element.properties.iter().position(|p| matches!(p, Property::Scalar { name, .. } if name == axis))
            };
            let axes = [position_of("x"), position_of("y"), position_of("z")];
            let [Some(x), Some(y), Some(z)] = axes else {
                return Err(parse_error("the vertex element needs scalar properties x, y and z"));
            };
            mesh.vertices.reserve(3 * reserve);
            let mut row = vec![0.0; element.properties.len()];
            for v in 0..element.count {
                for (k, property) in element.properties.iter().enumerate() {
                    match property {
                        Property::Scalar { ty, .. } => row[k] = body.read(*ty)?,
                        Property::List { name, count, item } => skip_list(&mut body, *count, *item, name)?,
                    }
                }
                body.end_row(&|| format!("vertex {v}"))?;
                mesh.vertices.extend([row[x], row[y], row[z]]);
            }
        } else if let Some(indices) = indices {
            let strips = element.name == "tristrips";
            if !strips {
                mesh.faces.reserve(reserve);
            }
            for f in 0..element.count {
                let what = || format!("{} {f}", element.name);
                for (k, property) in element.properties.iter().enumerate() {
                    match property {
                        Property::Scalar { ty, .. } => {
                            body.read(*ty)?;
                        }
                        Property::List { name, count, item } if k != indices => {
                            skip_list(&mut body, *count, *item, name)?
                        }
                        Property::List { count, item, .. } => {
                            let length = body.read_index(*count, &what)?;
                            polygon.clear();
                            for _ in 0..length {
                                // In strips, -1 ends one strip and starts the next.
                                let index = if strips && body.read_minus_one(*item)? {
                                    usize::MAX
                                } else {
                                    body.read_index(*item, &what)?
                                };
                                polygon.push(index);
                            }
                            let largest = polygon.iter().copied().filter(|&i| i != usize::MAX).max();
                            let num_vertices = mesh.num_vertices();
                            match largest {
                                Some(v) if seen_vertices && v >= num_vertices => {
                                    return Err(parse_error(format!(
                                        "{}: refers to vertex {v}, but the file has {num_vertices} vertices",
                                        what()
                                    )));
                                }
                                Some(v) if !seen_vertices => unchecked.push((what(), v)),
                                _ => {}
                            }
                            if strips {
                                push_strips(&mut mesh.faces, &polygon);
                            } else {
                                push_fan(&mut mesh.faces, &polygon, what)?;
                            }
                        }
                    }
                }
                body.end_row(&what)?;
            }
        } else if element.properties.is_empty() {
            // An element without properties takes no bytes, whatever count it claims.
        } else {
            let is_index_list = |p: &&Property| matches!(p, Property::List { name, .. } if name == "vertex_indices" || name == "vertex_index");
            if !has_faces && let Some(Property::List { name, .. }) = element.properties.iter().find(is_index_list) {
                return Err(parse_error(format!(
                    "element '{}' has a list '{name}', but only the polygons of a 'face' element \
                     (or the strips of a 'tristrips' element) are read",
                    element.name
                )));
            }
            for row in 0..element.count {
                for property in &element.properties {
                    match property {
                        Property::Scalar { ty, .. } => {
                            body.read(*ty)?;
                        }
                        Property::List { name, count, item } => skip_list(&mut body, *count, *item, name)?,
                    }
                }
                body.end_row(&|| format!("{} {row}", element.name))?;
            }
        }
    }
    if !seen_vertices {
        return Err(parse_error("the file has no vertex element"));
    }
    body.check_end()?;
    let num_vertices = mesh.num_vertices();
    if let Some((what, v)) = unchecked.into_iter().find(|&(_, v)| v >= num_vertices) {
        return Err(parse_error(format!("{what}: refers to vertex {v}, but the file has {num_vertices} vertices")));
    }
    Ok(mesh)
}

/// The position of a face element's list of vertex indices: `vertex_indices` or
/// `vertex_index`, else its only list.
fn index_list(element: &Element) -> Result<usize> {
    let lists: Vec<usize> =
        (0..element.properties.len()).filter(|&k| matches!(element.properties[k], Property::List { .. })).collect();
    let named = lists.iter().copied().find(|&k| {
        matches!(&element.properties[k], Property::List { name, .. } if name == "vertex_indices" || name == "vertex_index")
    });
    named
        .or(if lists.len() == 1 { Some(lists[0]) } else { None })
        .ok_or_else(|| parse_error(format!("the {} element has no list property vertex_indices", element.name)))
}

/// The triangles of triangle strips: `strips` holds vertex ids, `usize::MAX` ending a strip.
/// Triangle `k` of a strip is `(s[k], s[k+1], s[k+2])`, its first two corners swapped for odd
/// `k` so that every triangle keeps the strip's orientation; triangles with a repeated vertex
/// (which writers use to join strips) are dropped.
fn push_strips(faces: &mut Vec<[usize; 3]>, strips: &[usize]) {
    for strip in strips.split(|&i| i == usize::MAX) {
        for (k, corners) in strip.windows(3).enumerate() {
            let [a, b, c] = [corners[0], corners[1], corners[2]];
            if a != b && b != c && a != c {
                faces.push(if k % 2 == 0 { [a, b, c] } else { [b, a, c] });
            }
        }
    }
}

fn skip_list(body: &mut Body<'_>, count: ScalarType, item: ScalarType, name: &str) -> Result<()> {
    let length = body.read_index(count, &|| format!("the length of list '{name}'"))?;
    if body.format != Format::Ascii {
        let size = length
            .checked_mul(item.size())
            .filter(|&s| s <= body.remaining())
            .ok_or_else(|| parse_error("the file ends before its data does (truncated?)"))?;
        body.position += size;
        return Ok(());
    }
    for _ in 0..length {
        body.read(item)?;
    }
    Ok(())
}
