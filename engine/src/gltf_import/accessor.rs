//! Checks of the accessors a primitive reads, before the `gltf` crate's reader touches them
//! (the reader panics on element types it does not expect and its offset arithmetic is
//! unchecked): component and element types as glTF 2.0 allows them per semantic (on the
//! JSON, before the crate's validation), and the elements inside the buffer view and buffer
//! (checked arithmetic).

use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::Semantic;

/// What a primitive reads an accessor as: decides the types the accessor may have.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Use {
    /// `POSITION`: float VEC3.
    Position,
    /// `NORMAL`: float VEC3.
    Normal,
    /// `TEXCOORD_n`: float, or normalized unsigned byte / short, VEC2.
    TexCoord,
    /// `COLOR_n`: float, or normalized unsigned byte / short, VEC3 or VEC4.
    Color,
    /// Indices: unsigned byte / short / int SCALAR.
    Indices,
}

impl Use {
    /// The use of an attribute semantic this import checks (`None`: not read, not checked).
    pub(super) fn of(semantic: &Semantic) -> Option<Use> {
        match semantic {
            Semantic::Positions => Some(Use::Position),
            Semantic::Normals => Some(Use::Normal),
            Semantic::TexCoords(_) => Some(Use::TexCoord),
            Semantic::Colors(_) => Some(Use::Color),
            _ => None,
        }
    }

    fn allowed(self) -> &'static str {
        match self {
            Use::Position | Use::Normal => "float VEC3",
            Use::TexCoord => "float, or normalized unsigned byte / short, VEC2",
            Use::Color => "float, or normalized unsigned byte / short, VEC3 or VEC4",
            Use::Indices => "unsigned byte / short / int SCALAR",
        }
    }

    fn admits(self, data_type: DataType, dimensions: Dimensions, normalized: bool) -> bool {
        use DataType::{F32, U16, U32, U8};
        let float_or_unorm = data_type == F32 || (matches!(data_type, U8 | U16) && normalized);
        match self {
            Use::Position | Use::Normal => data_type == F32 && dimensions == Dimensions::Vec3,
            Use::TexCoord => float_or_unorm && dimensions == Dimensions::Vec2,
            Use::Color => {
                float_or_unorm && matches!(dimensions, Dimensions::Vec3 | Dimensions::Vec4)
            }
            Use::Indices => matches!(data_type, U8 | U16 | U32) && dimensions == Dimensions::Scalar,
        }
    }
}

/// Checks the component and element types of accessor `index` of the JSON, read as
/// `what` (e.g. `POSITION of mesh 0 primitive 1`) for `use_`; errors read `accessor N
/// (what): problem`. Runs before the `gltf` crate's validation, which reports unknown
/// component or element types itself.
pub(super) fn check_types(
    accessor: &gltf::json::Accessor,
    index: usize,
    use_: Use,
    what: &str,
) -> Result<(), String> {
    use gltf::json::validation::Checked::Valid;
    let (Valid(data_type), Valid(dimensions)) = (accessor.component_type, accessor.type_) else {
        return Ok(());
    };
    let (data_type, normalized) = (data_type.0, accessor.normalized);
    let problem = if normalized && matches!(data_type, DataType::F32 | DataType::U32) {
        format!("{data_type:?} components cannot be normalized")
    } else if !use_.admits(data_type, dimensions, normalized) {
        let norm = if normalized { "normalized " } else { "" };
        format!(
            "{norm}{data_type:?} {dimensions:?} is not allowed here; it must be {}",
            use_.allowed()
        )
    } else {
        return Ok(());
    };
    Err(format!("accessor {index} ({what}): {problem}"))
}

/// Checks that the elements of `accessor` (types already checked), read as `what`, lie
/// inside its buffer view and buffer; errors read `accessor N (what): problem`.
pub(super) fn check_accessor(
    accessor: &gltf::Accessor,
    buffers: &[Vec<u8>],
    what: &str,
) -> Result<(), String> {
    check_bounds(accessor, buffers)
        .map_err(|e| format!("accessor {} ({what}): {e}", accessor.index()))
}

fn check_bounds(accessor: &gltf::Accessor, buffers: &[Vec<u8>]) -> Result<(), String> {
    if accessor.sparse().is_some() {
        return Err("sparse accessors are not supported".into());
    }
    let view = accessor.view().ok_or("has no buffer view")?;
    let (count, offset, size) = (accessor.count(), accessor.offset(), accessor.size());
    if count == 0 {
        return Err("count is 0 (glTF requires at least 1)".into());
    }
    let stride = view.stride().unwrap_or(size);
    if stride < size {
        return Err(format!(
            "buffer view {} has byteStride {stride}, less than the {size}-byte element",
            view.index()
        ));
    }
    let end = (count - 1)
        .checked_mul(stride)
        .and_then(|n| n.checked_add(size))
        .and_then(|n| n.checked_add(offset));
    let fits = end.is_some_and(|end| end <= view.length());
    if !fits {
        let need = end.map_or("more than 2^64".to_string(), |e| e.to_string());
        return Err(format!(
            "{count} elements of {size} bytes (stride {stride}) at byteOffset {offset} need \
             {need} bytes, buffer view {} has {}",
            view.index(),
            view.length()
        ));
    }
    let buffer = view.buffer().index();
    let view_end = view.offset().checked_add(view.length());
    if view_end.is_none_or(|end| end > buffers[buffer].len()) {
        return Err(format!(
            "buffer view {} runs past buffer {buffer} ({} bytes)",
            view.index(),
            buffers[buffer].len()
        ));
    }
    Ok(())
}
