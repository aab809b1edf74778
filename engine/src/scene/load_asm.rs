//! A scene file's `Asm` program (vs_1_1 assembly): its `.vsh` file read (capped), its host
//! constants and DirectX 8 declaration checked, registered in the scene's library; errors
//! located at the object's `program` field.

use std::path::Path;

use super::error::SceneError;
use super::locate::Ctx;
use crate::file_input::read_text;
use crate::scene::Scene;
use crate::shader_program::ShaderProgram;

/// An `Asm` program's fields: the `.vsh` path, the host constants, the declaration.
pub(super) struct AsmSource<'a> {
    pub vs: &'a str,
    pub constants: &'a [(u16, [f32; 4])],
    pub declaration: Option<&'a str>,
}

/// An `Asm` program: the `.vsh` file read (capped), its constants checked, registered.
pub(super) fn build_asm(
    scene: &mut Scene,
    AsmSource {
        vs,
        constants,
        declaration,
    }: AsmSource<'_>,
    bindings: crate::vs_asm::wgsl::VsBindings,
    i: usize,
    ctx: &Ctx,
) -> Result<ShaderProgram, SceneError> {
    let err = |message: String| ctx.object_error(i, "program", message);
    let mut c = [[0.0f32; 4]; crate::vs_asm::isa::CONSTANTS as usize];
    for &(n, v) in constants {
        if n >= crate::vs_asm::isa::CONSTANTS || !v.iter().all(|x| x.is_finite()) {
            return Err(err(format!(
                "constant c{n}: registers are c0..=c95 and values finite"
            )));
        }
        c[n as usize] = v;
    }
    let base = ctx.file.parent().map(Path::to_path_buf).unwrap_or_default();
    let path = base.join(vs);
    let text = read_text(&path, crate::vs_asm::MAX_TEXT as u64, "vs_1_1 program")
        .map_err(|e| err(format!("cannot read {}: {e}", path.display())))?;
    let field = format!("objects[{i}].program.declaration");
    let declaration = crate::vs_asm::parse_declaration(declaration.unwrap_or(""), &field)
        .map_err(|e| err(e.to_string()))?;
    scene
        .programs
        .register_vertex_assembly_declared(
            &path.display().to_string(),
            &text,
            &declaration,
            &c,
            bindings,
        )
        .map_err(|e| err(e.to_string()))
}
