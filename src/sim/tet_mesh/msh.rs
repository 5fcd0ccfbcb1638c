//! Gmsh `.msh` files, ASCII formats 2.2 and 4.1: the tetrahedra (element type 4) and their
//! nodes; other element types (points, lines, triangles, ...) and sections are skipped.
//!
//! Nodes no tetrahedron refers to (geometry points, surface-only nodes) are dropped, the
//! others kept in file order, so every vertex of the mesh read has mass. Binary files and
//! format 4.0 are refused with an error saying so (re-export as ASCII 4.1 or 2.2).

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

use crate::error::{Error, Result};
use crate::mesh::io::{at_path, file_error, parse_error, read_bytes};

use super::TetMesh;

/// The Gmsh element type number of a 4-node tetrahedron.
const TETRAHEDRON: u32 = 4;

/// A Gmsh ASCII format version that [`write_msh`] writes (and [`parse_msh`] reads).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MshVersion {
    /// Format 2.2 (legacy, read by most tools).
    V2_2,
    /// Format 4.1 (Gmsh 4's default).
    V4_1,
}

/// The vertices (flat row-major) and tetrahedra of a `.msh` file's text, before validation.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct MshTetrahedra {
    /// Node coordinates `x0, y0, z0, x1, ...` of the nodes the tetrahedra use, in file order.
    pub vertices: Vec<f64>,
    /// The tetrahedra, indices into `vertices`.
    pub tetrahedra: Vec<[usize; 4]>,
}

/// Reads a Gmsh `.msh` file (ASCII 2.2 or 4.1) into a validated [`TetMesh`].
pub fn read_msh(path: impl AsRef<Path>) -> Result<TetMesh> {
    let path = path.as_ref();
    let bytes = read_bytes(path)?;
    let text = String::from_utf8(bytes)
        .map_err(|e| file_error(path, format!("the file is not text (binary .msh files are not supported): {e}")))?;
    at_path(path, parse_msh(&text))
}

/// Parses the text of a Gmsh `.msh` file (ASCII 2.2 or 4.1) into a validated [`TetMesh`]
/// (inverted or degenerate elements are errors, see [`TetMesh::new`]).
pub fn parse_msh(text: &str) -> Result<TetMesh> {
    let MshTetrahedra { vertices, tetrahedra } = parse_msh_tetrahedra(text)?;
    TetMesh::new(vertices, tetrahedra)
}

/// Parses the text of a Gmsh `.msh` file into its tetrahedra and their nodes, without
/// checking their geometry; fails with [`Error::MeshFile`] naming the line on malformed input.
pub fn parse_msh_tetrahedra(text: &str) -> Result<MshTetrahedra> {
    let mut lines = Lines::new(text);
    let mut version = None;
    let mut nodes: Option<Nodes> = None;
    let mut tetrahedra_tags: Option<Vec<[u64; 4]>> = None;
    while let Some((number, line)) = lines.next() {
        let Some(section) = line.strip_prefix('$') else {
            return Err(lines.error(number, format!("expected a section header like $Nodes, got {line:?}")));
        };
        match section {
            "MeshFormat" => version = Some(read_format(&mut lines)?),
            "Nodes" | "Elements" => {
                let Some(version) = version else {
                    return Err(lines.error(number, format!("${section} before $MeshFormat")));
                };
                if section == "Nodes" {
                    nodes = Some(match version {
                        MshVersion::V2_2 => read_nodes_2(&mut lines)?,
                        MshVersion::V4_1 => read_nodes_4(&mut lines)?,
                    });
                } else {
                    tetrahedra_tags = Some(match version {
                        MshVersion::V2_2 => read_elements_2(&mut lines)?,
                        MshVersion::V4_1 => read_elements_4(&mut lines)?,
                    });
                }
            }
            _ if section.starts_with("End") => {
                return Err(lines.error(number, format!("${section} without its opening section")));
            }
            _ => lines.skip_section(number, section)?,
        }
        if section == "Nodes" || section == "Elements" || section == "MeshFormat" {
            lines.expect_end(section)?;
        }
    }
    if version.is_none() {
        return Err(parse_error("no $MeshFormat section: not a Gmsh .msh file"));
    }
    let nodes = nodes.ok_or_else(|| parse_error("no $Nodes section"))?;
    let tags = tetrahedra_tags.ok_or_else(|| parse_error("no $Elements section"))?;
    if tags.is_empty() {
        return Err(parse_error("no tetrahedra (element type 4) in $Elements"));
    }
    let mut index_of_tag: HashMap<u64, usize> = HashMap::with_capacity(nodes.tags.len());
    for (i, &tag) in nodes.tags.iter().enumerate() {
        if index_of_tag.insert(tag, i).is_some() {
            return Err(parse_error(format!("node tag {tag} appears twice in $Nodes")));
        }
    }
    // Map node tags to file positions, then keep only the nodes the tetrahedra use.
    let mut tetrahedra = Vec::with_capacity(tags.len());
    let mut used = vec![false; nodes.tags.len()];
    for (e, tet) in tags.iter().enumerate() {
        let mut corners = [0; 4];
        for (corner, tag) in corners.iter_mut().zip(tet) {
            *corner = *index_of_tag.get(tag).ok_or_else(|| {
                parse_error(format!("tetrahedron {e} refers to node tag {tag}, which is not in $Nodes"))
            })?;
            used[*corner] = true;
        }
        tetrahedra.push(corners);
    }
    let mut new_index = vec![usize::MAX; used.len()];
    let mut vertices = Vec::with_capacity(3 * used.len());
    for (i, _) in used.iter().enumerate().filter(|(_, u)| **u) {
        new_index[i] = vertices.len() / 3;
        vertices.extend_from_slice(&nodes.coordinates[i]);
    }
    for tet in &mut tetrahedra {
        *tet = tet.map(|i| new_index[i]);
    }
    Ok(MshTetrahedra { vertices, tetrahedra })
}

/// The mesh as the text of an ASCII `.msh` file of `version` (node tags 1..=|V|, element tags
/// 1..=|T|, one volume entity); coordinates are written exactly (shortest round-trip form).
pub fn write_msh(mesh: &TetMesh, version: MshVersion) -> String {
    let (n, m) = (mesh.num_vertices(), mesh.num_elements());
    let mut out = String::with_capacity(40 * n + 30 * m + 200);
    let x = mesh.rest_positions();
    let node = |out: &mut String, v: usize| {
        let _ = writeln!(out, "{} {} {}", x[3 * v], x[3 * v + 1], x[3 * v + 2]);
    };
    match version {
        MshVersion::V2_2 => {
            let _ = write!(out, "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n{n}\n");
            for v in 0..n {
                let _ = write!(out, "{} ", v + 1);
                node(&mut out, v);
            }
            let _ = write!(out, "$EndNodes\n$Elements\n{m}\n");
            for (e, t) in mesh.tetrahedra().iter().enumerate() {
                let _ = writeln!(out, "{} 4 2 1 1 {} {} {} {}", e + 1, t[0] + 1, t[1] + 1, t[2] + 1, t[3] + 1);
            }
            out.push_str("$EndElements\n");
        }
        MshVersion::V4_1 => {
            let (lo, hi) = bounding_box(x);
            let _ = write!(
                out,
                "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Entities\n0 0 0 1\n1 {} {} {} {} {} {} 0 0\n$EndEntities\n",
                lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]
            );
            let _ = write!(out, "$Nodes\n1 {n} 1 {n}\n3 1 0 {n}\n");
            for v in 0..n {
                let _ = writeln!(out, "{}", v + 1);
            }
            for v in 0..n {
                node(&mut out, v);
            }
            let _ = write!(out, "$EndNodes\n$Elements\n1 {m} 1 {m}\n3 1 4 {m}\n");
            for (e, t) in mesh.tetrahedra().iter().enumerate() {
                let _ = writeln!(out, "{} {} {} {} {}", e + 1, t[0] + 1, t[1] + 1, t[2] + 1, t[3] + 1);
            }
            out.push_str("$EndElements\n");
        }
    }
    out
}

fn bounding_box(x: &[f64]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in x.chunks_exact(3) {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

struct Nodes {
    tags: Vec<u64>,
    coordinates: Vec<[f64; 3]>,
}

/// The non-blank lines of the text, trimmed, with their 1-based numbers.
struct Lines<'a> {
    inner: std::iter::Enumerate<std::str::Lines<'a>>,
}

impl<'a> Lines<'a> {
    fn new(text: &'a str) -> Self {
        Self { inner: text.lines().enumerate() }
    }

    fn next(&mut self) -> Option<(usize, &'a str)> {
        self.inner.by_ref().map(|(i, l)| (i + 1, l.trim())).find(|(_, l)| !l.is_empty())
    }

    fn error(&self, line: usize, reason: impl std::fmt::Display) -> Error {
        parse_error(format!("line {line}: {reason}"))
    }

    /// The next line, or an error saying what was expected when the text ends.
    fn line(&mut self, what: &str) -> Result<(usize, &'a str)> {
        self.next().ok_or_else(|| parse_error(format!("the file ends where {what} was expected")))
    }

    /// The next line as exactly `count` whitespace-separated numbers.
    fn numbers<T: std::str::FromStr>(&mut self, what: &str, count: usize) -> Result<(usize, Vec<T>)> {
        let (number, line) = self.line(what)?;
        let values = self.parse_all(number, line, what)?;
        if values.len() != count {
            return Err(self.error(number, format!("{what}: expected {count} numbers, got {}", values.len())));
        }
        Ok((number, values))
    }

    fn parse_all<T: std::str::FromStr>(&self, number: usize, line: &str, what: &str) -> Result<Vec<T>> {
        line.split_whitespace()
            .map(|token| {
                token.parse::<T>().map_err(|_| self.error(number, format!("{what}: {token:?} is not a number")))
            })
            .collect()
    }

    fn expect_end(&mut self, section: &str) -> Result<()> {
        let (number, line) = self.line(&format!("$End{section}"))?;
        if line.strip_prefix("$End") == Some(section) {
            Ok(())
        } else {
            Err(self.error(number, format!("expected $End{section}, got {line:?} (a count in ${section} is wrong?)")))
        }
    }

    fn skip_section(&mut self, opened: usize, section: &str) -> Result<()> {
        while let Some((_, line)) = self.next() {
            if line.strip_prefix("$End") == Some(section) {
                return Ok(());
            }
        }
        Err(self.error(opened, format!("${section} is never closed by $End{section}")))
    }
}

fn read_format(lines: &mut Lines) -> Result<MshVersion> {
    let (number, line) = lines.line("the format line `version file-type data-size`")?;
    let tokens: Vec<&str> = line.split_whitespace().collect();
    if tokens.len() != 3 {
        return Err(lines.error(number, format!("expected `version file-type data-size`, got {line:?}")));
    }
    if tokens[1] != "0" {
        return Err(lines.error(number, "binary .msh files are not supported; save the mesh as ASCII (2.2 or 4.1)"));
    }
    match tokens[0] {
        "2" | "2.0" | "2.1" | "2.2" => Ok(MshVersion::V2_2),
        "4.1" => Ok(MshVersion::V4_1),
        other => Err(lines.error(number, format!("format version {other} is not supported; save as 2.2 or 4.1"))),
    }
}

fn coordinates(lines: &Lines, number: usize, values: &[f64]) -> Result<[f64; 3]> {
    match values {
        [x, y, z, ..] => Ok([*x, *y, *z]),
        _ => Err(lines.error(number, format!("a node needs 3 coordinates, got {}", values.len()))),
    }
}

fn read_nodes_2(lines: &mut Lines) -> Result<Nodes> {
    let (_, count) = lines.numbers::<usize>("the number of nodes", 1)?;
    let count = count[0];
    let mut nodes = Nodes { tags: Vec::with_capacity(count.min(1 << 24)), coordinates: Vec::new() };
    for _ in 0..count {
        let (number, line) = lines.line("a node line `tag x y z`")?;
        let mut tokens = line.split_whitespace();
        let tag = tokens.next().and_then(|t| t.parse::<u64>().ok());
        let values: Vec<f64> = lines.parse_all(number, &tokens.collect::<Vec<_>>().join(" "), "node")?;
        let (Some(tag), 3) = (tag, values.len()) else {
            return Err(lines.error(number, format!("expected a node line `tag x y z`, got {line:?}")));
        };
        nodes.tags.push(tag);
        nodes.coordinates.push(coordinates(lines, number, &values)?);
    }
    Ok(nodes)
}

fn read_elements_2(lines: &mut Lines) -> Result<Vec<[u64; 4]>> {
    let (_, count) = lines.numbers::<usize>("the number of elements", 1)?;
    let mut tetrahedra = Vec::new();
    for _ in 0..count[0] {
        let (number, line) = lines.line("an element line `tag type num-tags tags... nodes...`")?;
        let values: Vec<u64> = lines.parse_all(number, line, "element")?;
        let first_node = values.get(2).and_then(|&tags| usize::try_from(tags).ok()).and_then(|t| t.checked_add(3));
        let Some(first_node) = first_node.filter(|&first| first <= values.len()) else {
            return Err(lines.error(number, format!("expected `tag type num-tags tags... nodes...`, got {line:?}")));
        };
        if values[1] == TETRAHEDRON as u64 {
            let nodes = &values[first_node..];
            let Ok(corners) = <[u64; 4]>::try_from(nodes) else {
                return Err(lines.error(number, format!("a tetrahedron needs 4 nodes, got {}", nodes.len())));
            };
            tetrahedra.push(corners);
        }
    }
    Ok(tetrahedra)
}

fn read_nodes_4(lines: &mut Lines) -> Result<Nodes> {
    let (_, header) = lines.numbers::<usize>("`numEntityBlocks numNodes minNodeTag maxNodeTag`", 4)?;
    let (blocks, count) = (header[0], header[1]);
    let mut nodes = Nodes { tags: Vec::with_capacity(count.min(1 << 24)), coordinates: Vec::new() };
    for _ in 0..blocks {
        let (number, block) =
            lines.numbers::<usize>("a node block header `entityDim entityTag parametric numNodesInBlock`", 4)?;
        let (dim, parametric, in_block) = (block[0], block[2], block[3]);
        if parametric > 1 || dim > 3 {
            return Err(lines.error(number, format!("bad node block header {block:?}")));
        }
        for _ in 0..in_block {
            let (_, tag) = lines.numbers::<u64>("a node tag", 1)?;
            nodes.tags.push(tag[0]);
        }
        let per_node = 3 + parametric * dim;
        for _ in 0..in_block {
            let (number, values) = lines.numbers::<f64>("a node's coordinates `x y z`", per_node)?;
            nodes.coordinates.push(coordinates(lines, number, &values)?);
        }
    }
    if nodes.tags.len() != count {
        return Err(parse_error(format!("$Nodes announces {count} nodes but its blocks hold {}", nodes.tags.len())));
    }
    Ok(nodes)
}

fn read_elements_4(lines: &mut Lines) -> Result<Vec<[u64; 4]>> {
    let (_, header) = lines.numbers::<usize>("`numEntityBlocks numElements minElementTag maxElementTag`", 4)?;
    let (blocks, count) = (header[0], header[1]);
    let mut tetrahedra = Vec::new();
    let mut seen = 0;
    for _ in 0..blocks {
        let (_, block) =
            lines.numbers::<u64>("an element block header `entityDim entityTag elementType numElementsInBlock`", 4)?;
        let (element_type, in_block) = (block[2], block[3] as usize);
        for _ in 0..in_block {
            let (number, line) = lines.line("an element line `tag nodes...`")?;
            if element_type == TETRAHEDRON as u64 {
                let values: Vec<u64> = lines.parse_all(number, line, "element")?;
                let Ok(corners) = <[u64; 4]>::try_from(&values[1.min(values.len())..]) else {
                    return Err(lines.error(number, format!("a tetrahedron line is `tag n0 n1 n2 n3`, got {line:?}")));
                };
                tetrahedra.push(corners);
            }
        }
        seen += in_block;
    }
    if seen != count {
        return Err(parse_error(format!("$Elements announces {count} elements but its blocks hold {seen}")));
    }
    Ok(tetrahedra)
}
