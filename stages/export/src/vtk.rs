//! Particle snapshots as VTK XML PolyData (`.vtp`) for ParaView.
//!
//! Each particle is a vertex cell so ParaView draws it with any representation; velocity,
//! density, pressure, phase and the stable particle `id` are point data and the simulated time is the `TimeValue`
//! field ParaView uses for animations. ASCII is readable by eye; the default "appended raw"
//! encoding stores the arrays as little-endian binary after the XML, about 3× smaller and
//! far faster to write.

use glam::Vec3A;
use spherode_core::atomic_file::write_atomic;
use spherode_core::{Error, Location, Particles, Phase, Result};
use std::io::Write;
use std::path::Path;

/// One named array of a snapshot, as VTK types it.
enum Array<'a> {
    F32 {
        name: &'a str,
        components: usize,
        data: Vec<f32>,
    },
    U8 {
        name: &'a str,
        data: Vec<u8>,
    },
    U32 {
        name: &'a str,
        data: Vec<u32>,
    },
    I64 {
        name: &'a str,
        data: Vec<i64>,
    },
}

impl Array<'_> {
    fn header(&self, format: &str, offset: Option<usize>) -> String {
        let (ty, name, comps) = match self {
            Array::F32 {
                name, components, ..
            } => ("Float32", *name, *components),
            Array::U8 { name, .. } => ("UInt8", *name, 1),
            Array::U32 { name, .. } => ("UInt32", *name, 1),
            Array::I64 { name, .. } => ("Int64", *name, 1),
        };
        let off = offset
            .map(|o| format!(" offset=\"{o}\""))
            .unwrap_or_default();
        format!("<DataArray type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{comps}\" format=\"{format}\"{off}")
    }

    fn bytes(&self) -> Vec<u8> {
        match self {
            Array::F32 { data, .. } => data.iter().flat_map(|v| v.to_le_bytes()).collect(),
            Array::U8 { data, .. } => data.clone(),
            Array::U32 { data, .. } => data.iter().flat_map(|v| v.to_le_bytes()).collect(),
            Array::I64 { data, .. } => data.iter().flat_map(|v| v.to_le_bytes()).collect(),
        }
    }

    fn ascii(&self) -> String {
        let items: Vec<String> = match self {
            Array::F32 { data, .. } => data.iter().map(|v| v.to_string()).collect(),
            Array::U8 { data, .. } => data.iter().map(|v| v.to_string()).collect(),
            Array::U32 { data, .. } => data.iter().map(|v| v.to_string()).collect(),
            Array::I64 { data, .. } => data.iter().map(|v| v.to_string()).collect(),
        };
        items.join(" ")
    }
}

/// Writes the particles (without walls when `skip_boundary`) at simulated `time` to `path`
/// as `.vtp`, atomically; ASCII or appended raw binary.
pub fn write_particles_vtp(
    path: &Path,
    particles: &Particles,
    time: f64,
    ascii: bool,
    skip_boundary: bool,
) -> Result<()> {
    let keep: Vec<usize> = (0..particles.len())
        .filter(|&i| !(skip_boundary && particles.phase[i] == Phase::Boundary))
        .collect();
    let n = keep.len();
    let v3 = |f: &dyn Fn(usize) -> Vec3A| keep.iter().flat_map(|&i| f(i).to_array()).collect();
    let point_data = [
        Array::F32 {
            name: "velocity",
            components: 3,
            data: v3(&|i| particles.velocity[i]),
        },
        Array::F32 {
            name: "density",
            components: 1,
            data: keep.iter().map(|&i| particles.density[i]).collect(),
        },
        Array::F32 {
            name: "pressure",
            components: 1,
            data: keep.iter().map(|&i| particles.pressure[i]).collect(),
        },
        Array::F32 {
            name: "eroded_depth",
            components: 1,
            data: keep
                .iter()
                .map(|&i| particles.depth.get(i).copied().unwrap_or(0.0))
                .collect(),
        },
        Array::U8 {
            name: "phase",
            data: keep.iter().map(|&i| particles.phase[i].code()).collect(),
        },
        Array::U32 {
            name: "id",
            data: keep.iter().map(|&i| particles.id[i]).collect(),
        },
    ];
    let points = Array::F32 {
        name: "Points",
        components: 3,
        data: v3(&|i| particles.position[i]),
    };
    let verts = [
        Array::I64 {
            name: "connectivity",
            data: (0..n as i64).collect(),
        },
        Array::I64 {
            name: "offsets",
            data: (1..=n as i64).collect(),
        },
    ];

    let format = if ascii { "ascii" } else { "appended" };
    let mut offset = 0usize;
    let mut blobs: Vec<Vec<u8>> = Vec::new();
    let mut xml = String::new();
    let mut emit = |xml: &mut String, a: &Array| {
        if ascii {
            xml.push_str(&format!(
                "{}>\n{}\n</DataArray>\n",
                a.header(format, None),
                a.ascii()
            ));
        } else {
            let bytes = a.bytes();
            xml.push_str(&format!("{}/>\n", a.header(format, Some(offset))));
            offset += 8 + bytes.len();
            blobs.push(bytes);
        }
    };
    xml.push_str("<?xml version=\"1.0\"?>\n");
    xml.push_str("<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<PolyData>\n");
    xml.push_str(&format!(
        "<FieldData>\n<DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">\n{time}\n</DataArray>\n</FieldData>\n"
    ));
    xml.push_str(&format!(
        "<Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
    ));
    xml.push_str("<PointData Scalars=\"density\" Vectors=\"velocity\">\n");
    for a in &point_data {
        emit(&mut xml, a);
    }
    xml.push_str("</PointData>\n<Points>\n");
    emit(&mut xml, &points);
    xml.push_str("</Points>\n<Verts>\n");
    for a in &verts {
        emit(&mut xml, a);
    }
    xml.push_str("</Verts>\n</Piece>\n</PolyData>\n");
    write_atomic(path, |out| {
        out.write_all(xml.as_bytes())?;
        if !ascii {
            out.write_all(b"<AppendedData encoding=\"raw\">\n_")?;
            for b in &blobs {
                out.write_all(&(b.len() as u64).to_le_bytes())?;
                out.write_all(b)?;
            }
            out.write_all(b"\n</AppendedData>\n")?;
        }
        out.write_all(b"</VTKFile>\n")
    })
}

/// Reads back a `.vtp` written by [`write_particles_vtp`] (either encoding), for round-trip
/// tests and for tools that compare runs. Not a general VTK reader.
pub fn read_particles_vtp(path: &Path) -> Result<Particles> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let bad = |m: String| Error::parse(Location::file(path), m);
    let xml_end = find(&bytes, b"<AppendedData").unwrap_or(bytes.len());
    let xml =
        std::str::from_utf8(&bytes[..xml_end]).map_err(|_| bad("XML part is not UTF-8".into()))?;
    let appended = find(&bytes, b"encoding=\"raw\">").map(|at| {
        let start = at + b"encoding=\"raw\">".len();
        let underscore = bytes[start..]
            .iter()
            .position(|&b| b == b'_')
            .map_or(start, |k| start + k + 1);
        &bytes[underscore..]
    });
    let array = |name: &str| -> Result<Vec<f64>> {
        let tag = format!("Name=\"{name}\"");
        let at = xml
            .find(&tag)
            .ok_or_else(|| bad(format!("no '{name}' array")))?;
        let open_end = at
            + xml[at..]
                .find('>')
                .ok_or_else(|| bad(format!("'{name}': unclosed tag")))?;
        let tag_text = &xml[at..open_end];
        let ty = xml[..at]
            .rsplit("type=\"")
            .next()
            .and_then(|s| s.split('"').next())
            .unwrap_or("");
        if tag_text.contains("format=\"ascii\"") {
            let body = &xml[open_end + 1..];
            let body = &body[..body
                .find("</DataArray>")
                .ok_or_else(|| bad(format!("'{name}': unclosed")))?];
            body.split_whitespace()
                .map(|t| {
                    t.parse::<f64>()
                        .map_err(|_| bad(format!("'{name}': bad number '{t}'")))
                })
                .collect()
        } else {
            let off: usize = tag_text
                .split("offset=\"")
                .nth(1)
                .and_then(|s| s.split('"').next())
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| bad(format!("'{name}': no offset")))?;
            let data = appended.ok_or_else(|| bad("no AppendedData".into()))?;
            let len_bytes = data
                .get(off..off + 8)
                .ok_or_else(|| bad(format!("'{name}': truncated")))?;
            let len = u64::from_le_bytes(len_bytes.try_into().expect("8 bytes")) as usize;
            let raw = data
                .get(off + 8..off + 8 + len)
                .ok_or_else(|| bad(format!("'{name}': truncated")))?;
            Ok(match ty {
                "Float32" => raw
                    .chunks_exact(4)
                    .map(|c| f32::from_le_bytes(c.try_into().unwrap()) as f64)
                    .collect(),
                "UInt8" => raw.iter().map(|&b| b as f64).collect(),
                "UInt32" => raw
                    .chunks_exact(4)
                    .map(|c| u32::from_le_bytes(c.try_into().unwrap()) as f64)
                    .collect(),
                "Int64" => raw
                    .chunks_exact(8)
                    .map(|c| i64::from_le_bytes(c.try_into().unwrap()) as f64)
                    .collect(),
                other => return Err(bad(format!("'{name}': unsupported type {other}"))),
            })
        }
    };
    let (pos, vel) = (array("Points")?, array("velocity")?);
    let (rho, p, phase) = (array("density")?, array("pressure")?, array("phase")?);
    let n = rho.len();
    // Frames from before particles had ids have no `id` array; they get ids in file order.
    let id = match xml.contains("Name=\"id\"") {
        true => array("id")?,
        false => (0..n).map(|i| i as f64).collect(),
    };
    // Likewise frames from before the eroded depth: zero.
    let depth = match xml.contains("Name=\"eroded_depth\"") {
        true => array("eroded_depth")?,
        false => vec![0.0; n],
    };
    let lengths = [
        pos.len(),
        vel.len(),
        3 * p.len(),
        3 * phase.len(),
        3 * id.len(),
        3 * depth.len(),
    ];
    if lengths.iter().any(|&l| l != 3 * n) {
        return Err(bad("arrays differ in length".into()));
    }
    let mut out = Particles::default();
    for i in 0..n {
        let v3 = |a: &[f64]| Vec3A::new(a[3 * i] as f32, a[3 * i + 1] as f32, a[3 * i + 2] as f32);
        let ph = Phase::from_code(phase[i] as u8)
            .ok_or_else(|| bad(format!("particle {i}: bad phase")))?;
        out.push(v3(&pos), v3(&vel), 0.0, ph);
        out.density[i] = rho[i] as f32;
        out.pressure[i] = p[i] as f32;
        out.id[i] = id[i] as u32;
        out.depth[i] = depth[i] as f32;
    }
    Ok(out)
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}
