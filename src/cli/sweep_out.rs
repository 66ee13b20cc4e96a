//! `tiltlab sweep`'s table writers: CSV (the csv crate) and Parquet (the
//! parquet crate's column writers, one row group per chunk of rows, Snappy).
//!
//! Both take the same cells. CSV writes numbers in Rust's shortest form
//! that reads back to the same bits, booleans as `true` / `false`, and an
//! empty field for a missing value; Parquet marks the missing as null.

use std::fs::File;
use std::io::Write;
use std::path::Path;
use std::sync::Arc;

use parquet::basic::{Compression, LogicalType, Repetition, Type as Physical};
use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int32Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

/// A column's type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    F64,
    Bool,
    I32,
    Str,
}

/// A column: name (with its unit), type, whether a row may lack it.
#[derive(Clone, Debug)]
pub struct Column {
    pub name: String,
    pub kind: Kind,
    pub optional: bool,
}

impl Column {
    pub fn new(name: impl Into<String>, kind: Kind, optional: bool) -> Self {
        Self {
            name: name.into(),
            kind,
            optional,
        }
    }
}

/// One value of a row.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    F64(f64),
    Bool(bool),
    I32(i32),
    Str(String),
    Empty,
}

/// Where rows go.
pub enum Sink {
    Csv(Box<csv::Writer<Box<dyn Write>>>),
    Parquet(Box<SerializedFileWriter<File>>, Vec<Column>),
}

impl Sink {
    /// A CSV sink on `path` (`-`: standard output), header written.
    pub fn csv(path: &Path, columns: &[Column]) -> Result<Self, String> {
        let out: Box<dyn Write> = if path.as_os_str() == "-" {
            Box::new(std::io::stdout())
        } else {
            Box::new(File::create(path).map_err(|e| format!("{}: {e}", path.display()))?)
        };
        let mut w = csv::WriterBuilder::new().from_writer(out);
        w.write_record(columns.iter().map(|c| c.name.as_str()))
            .map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(Self::Csv(Box::new(w)))
    }

    /// A Parquet sink on `path`.
    pub fn parquet(path: &Path, columns: &[Column]) -> Result<Self, String> {
        let err = |e: parquet::errors::ParquetError| format!("{}: {e}", path.display());
        let fields = columns
            .iter()
            .map(|c| {
                let physical = match c.kind {
                    Kind::F64 => Physical::DOUBLE,
                    Kind::Bool => Physical::BOOLEAN,
                    Kind::I32 => Physical::INT32,
                    Kind::Str => Physical::BYTE_ARRAY,
                };
                let rep = if c.optional {
                    Repetition::OPTIONAL
                } else {
                    Repetition::REQUIRED
                };
                let b = Type::primitive_type_builder(&c.name, physical).with_repetition(rep);
                let b = if c.kind == Kind::Str {
                    b.with_logical_type(Some(LogicalType::String))
                } else {
                    b
                };
                b.build().map(Arc::new)
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(err)?;
        let schema = Type::group_type_builder("sweep")
            .with_fields(fields)
            .build()
            .map_err(err)?;
        let props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .build();
        let file = File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let w = SerializedFileWriter::new(file, Arc::new(schema), Arc::new(props)).map_err(err)?;
        Ok(Self::Parquet(Box::new(w), columns.to_vec()))
    }

    /// Writes `rows` (a Parquet row group).
    pub fn write(&mut self, rows: &[Vec<Cell>]) -> Result<(), String> {
        match self {
            Self::Csv(w) => {
                for row in rows {
                    w.write_record(row.iter().map(|c| match c {
                        Cell::F64(v) => v.to_string(),
                        Cell::Bool(b) => b.to_string(),
                        Cell::I32(i) => i.to_string(),
                        Cell::Str(s) => s.clone(),
                        Cell::Empty => String::new(),
                    }))
                    .map_err(|e| e.to_string())?;
                }
                Ok(())
            }
            Self::Parquet(w, columns) => {
                if rows.is_empty() {
                    return Ok(());
                }
                write_row_group(w, columns, rows).map_err(|e| e.to_string())
            }
        }
    }

    /// Flushes and closes the file.
    pub fn finish(self) -> Result<(), String> {
        match self {
            Self::Csv(mut w) => w.flush().map_err(|e| e.to_string()),
            Self::Parquet(w, _) => w.close().map(|_| ()).map_err(|e| e.to_string()),
        }
    }
}

fn write_row_group(
    w: &mut SerializedFileWriter<File>,
    columns: &[Column],
    rows: &[Vec<Cell>],
) -> parquet::errors::Result<()> {
    let mut group = w.next_row_group()?;
    for (i, c) in columns.iter().enumerate() {
        let Some(mut col) = group.next_column()? else {
            break;
        };
        let cells = rows.iter().map(|r| &r[i]);
        let def: Vec<i16> = cells
            .clone()
            .map(|x| i16::from(*x != Cell::Empty))
            .collect();
        let def = c.optional.then_some(def.as_slice());
        match c.kind {
            Kind::F64 => {
                let v: Vec<f64> = cells
                    .filter_map(|x| match x {
                        Cell::F64(v) => Some(*v),
                        _ => None,
                    })
                    .collect();
                col.typed::<DoubleType>().write_batch(&v, def, None)?;
            }
            Kind::Bool => {
                let v: Vec<bool> = cells
                    .filter_map(|x| match x {
                        Cell::Bool(v) => Some(*v),
                        _ => None,
                    })
                    .collect();
                col.typed::<BoolType>().write_batch(&v, def, None)?;
            }
            Kind::I32 => {
                let v: Vec<i32> = cells
                    .filter_map(|x| match x {
                        Cell::I32(v) => Some(*v),
                        _ => None,
                    })
                    .collect();
                col.typed::<Int32Type>().write_batch(&v, def, None)?;
            }
            Kind::Str => {
                let v: Vec<ByteArray> = cells
                    .filter_map(|x| match x {
                        Cell::Str(s) => Some(ByteArray::from(s.as_str())),
                        _ => None,
                    })
                    .collect();
                col.typed::<ByteArrayType>().write_batch(&v, def, None)?;
            }
        }
        col.close()?;
    }
    group.close()?;
    Ok(())
}
