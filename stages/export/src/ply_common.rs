//! What the cloud and particle PLY files share: headers, atomic writing through ply-rs-bw,
//! and reading with errors that name the file (and line, where the parser knows it).

use ply_rs_bw::parser::{Parser, Reader};
use ply_rs_bw::ply::{
    Addable, ElementDef, Encoding, Header, PropertyAccess, PropertyDef, PropertyType, ScalarType,
};
use ply_rs_bw::writer::Writer;
use spherode_core::atomic_file::write_atomic;
use spherode_core::{Error, Location, Result};
use std::io::BufReader;
use std::path::Path;

/// A header with one element of `count` items with scalar `properties`.
pub(crate) fn header(
    ascii: bool,
    element: &str,
    count: usize,
    properties: &[(&str, ScalarType)],
    comment: &str,
) -> Header {
    let mut h = Header::new();
    h.encoding = if ascii {
        Encoding::Ascii
    } else {
        Encoding::BinaryLittleEndian
    };
    h.comments.push(comment.to_string());
    let mut e = ElementDef::new(element.to_string());
    e.count = count;
    for (name, t) in properties {
        e.properties.add(PropertyDef::new(
            name.to_string(),
            PropertyType::Scalar(t.clone()),
        ));
    }
    h.elements.add(e);
    h
}

/// Writes `header` and then `items` (one element each) to `path`, atomically.
pub(crate) fn write_ply<E: PropertyAccess>(
    path: &Path,
    header: &Header,
    element: &str,
    items: impl Iterator<Item = E>,
) -> Result<()> {
    let def = header.elements[element].clone();
    let writer = Writer::<E>::new();
    write_atomic(path, |out| {
        writer.write_header(out, header)?;
        for item in items {
            match header.encoding {
                Encoding::Ascii => writer.write_ascii_element(out, &item, &def)?,
                Encoding::BinaryLittleEndian => {
                    writer.write_little_endian_element(out, &item, &def)?
                }
                Encoding::BinaryBigEndian => writer.write_big_endian_element(out, &item, &def)?,
            };
        }
        Ok(())
    })
}

/// Reads the header and the elements called `element` of the PLY file at `path`.
pub(crate) fn read_ply<E: PropertyAccess>(path: &Path, element: &str) -> Result<(Header, Vec<E>)> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut reader = Reader::new(BufReader::new(file));
    let parser = Parser::<E>::new();
    let bad = |e: ply_rs_bw::parser::ParseError| {
        let location = match e.line() {
            Some(line) => Location::at(path, line, None),
            None => Location::file(path),
        };
        Error::parse(location, format!("PLY: {e}"))
    };
    let header = parser.read_header(&mut reader).map_err(bad)?;
    let mut items = None;
    for (name, def) in &header.elements {
        let list = parser
            .read_payload_for_element(&mut reader, def, &header)
            .map_err(bad)?;
        if name == element {
            items = Some(list);
        }
    }
    let items = items.ok_or_else(|| {
        Error::parse(
            Location::file(path),
            format!("PLY has no '{element}' element"),
        )
    })?;
    Ok((header, items))
}

/// True when the header's `element` declares property `name`.
pub(crate) fn has_property(header: &Header, element: &str, name: &str) -> bool {
    header
        .elements
        .get(element)
        .is_some_and(|e| e.properties.contains_key(name))
}
