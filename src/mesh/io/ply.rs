//! PLY (Stanford polygon format): ASCII, binary little-endian and binary big-endian.
//!
//! The `vertex` element's `x`, `y`, `z` properties (any numeric type) give positions and the
//! `face` element's list property `vertex_indices` (or `vertex_index`, or its only list) gives
//! polygons; every other property and element is read past and dropped.

use std::path::Path;

use crate::error::Result;

use super::{TriangleMesh, at_path, check_face_indices, parse_error, push_fan, read_bytes};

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
    let mut offset = 0;
    let next_line = |offset: &mut usize| -> Option<String> {
        if *offset >= bytes.len() {
            return None;
        }
        let end = bytes[*offset..].iter().position(|&b| b == b'\n').map_or(bytes.len(), |p| *offset + p);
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
        let bad = |what: &str| parse_error(format!("header line {line_number} '{line}': {what}"));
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
            return self.read_ascii();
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

    fn read_ascii(&mut self) -> Result<f64> {
        let rest = &self.bytes[self.position..];
        let start = rest
            .iter()
            .position(|b| !b.is_ascii_whitespace())
            .ok_or_else(|| parse_error("the file ends before its data does (truncated?)"))?;
        let length = rest[start..].iter().position(|b| b.is_ascii_whitespace()).unwrap_or(rest.len() - start);
        let token = &rest[start..start + length];
        self.position += start + length;
        std::str::from_utf8(token)
            .ok()
            .and_then(|t| t.parse::<f64>().ok())
            .ok_or_else(|| parse_error(format!("'{}' in the data is not a number", String::from_utf8_lossy(token))))
    }

    fn read_index(&mut self, ty: ScalarType, what: &dyn Fn() -> String) -> Result<usize> {
        let value = self.read(ty)?;
        if value >= 0.0 && value.fract() == 0.0 && value < 1e15 {
            Ok(value as usize)
        } else {
            Err(parse_error(format!("{}: {value} is not a valid index or count", what())))
        }
    }

    fn remaining(&self) -> usize {
        self.bytes.len() - self.position
    }
}

/// Parses PLY bytes (ASCII or binary of either byte order) into positions and fan-triangulated
/// faces; fails with an error naming the problem on a malformed, truncated or inconsistent file.
pub fn parse_ply(bytes: &[u8]) -> Result<TriangleMesh> {
    let header = parse_header(bytes)?;
    let mut body = Body { bytes, position: header.body_start, format: header.format };
    let mut mesh = TriangleMesh::default();
    let mut seen_vertices = false;
    let mut polygon = Vec::new();
    for element in &header.elements {
        // Bound allocations by the data actually present, not by a count a broken header claims.
        let reserve = element.count.min(body.remaining());
        match element.name.as_str() {
            "vertex" => {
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
                for _ in 0..element.count {
                    for (k, property) in element.properties.iter().enumerate() {
                        match property {
                            Property::Scalar { ty, .. } => row[k] = body.read(*ty)?,
                            Property::List { name, count, item } => skip_list(&mut body, *count, *item, name)?,
                        }
                    }
                    mesh.vertices.extend([row[x], row[y], row[z]]);
                }
            }
            "face" => {
                let lists: Vec<usize> = (0..element.properties.len())
                    .filter(|&k| matches!(element.properties[k], Property::List { .. }))
                    .collect();
                let named = lists.iter().copied().find(|&k| {
                    matches!(&element.properties[k], Property::List { name, .. } if name == "vertex_indices" || name == "vertex_index")
                });
                let indices = named
                    .or(if lists.len() == 1 { Some(lists[0]) } else { None })
                    .ok_or_else(|| parse_error("the face element has no list property vertex_indices"))?;
                mesh.faces.reserve(reserve);
                for f in 0..element.count {
                    for (k, property) in element.properties.iter().enumerate() {
                        match property {
                            Property::Scalar { ty, .. } => {
                                body.read(*ty)?;
                            }
                            Property::List { name, count, item } if k != indices => {
                                skip_list(&mut body, *count, *item, name)?
                            }
                            Property::List { count, item, .. } => {
                                let what = || format!("face {f}");
                                let length = body.read_index(*count, &what)?;
                                polygon.clear();
                                for _ in 0..length {
                                    polygon.push(body.read_index(*item, &what)?);
                                }
                                push_fan(&mut mesh.faces, &polygon, what)?;
                            }
                        }
                    }
                }
            }
            // An element without properties takes no bytes, whatever count it claims.
            _ if element.properties.is_empty() => {}
            _ => {
                for _ in 0..element.count {
                    for property in &element.properties {
                        match property {
                            Property::Scalar { ty, .. } => {
                                body.read(*ty)?;
                            }
                            Property::List { name, count, item } => skip_list(&mut body, *count, *item, name)?,
                        }
                    }
                }
            }
        }
    }
    if !seen_vertices {
        return Err(parse_error("the file has no vertex element"));
    }
    check_face_indices(&mesh.faces, mesh.num_vertices())?;
    Ok(mesh)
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
