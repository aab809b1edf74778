//! A scene file's `Asm` program (a vs_1_1 and/or ps_1_x assembly pair): its `.vsh` and
//! `.psh` files read (capped), its host constants and DirectX 8 declaration checked,
//! registered in the scene's library; errors located at the object's `program` field.

use super::error::SceneError;
use super::locate::Ctx;
use crate::file_input::read_text;
use crate::scene::Scene;
use crate::shader_program::ShaderProgram;

/// An `Asm` program's fields: the `.vsh` and `.psh` paths, the host constants, the
/// declaration.
pub(super) struct AsmSource<'a> {
    pub vs: Option<&'a str>,
    pub ps: Option<&'a str>,
    pub ps_constants: &'a [(u8, [f32; 4])],
    pub constants: &'a [(u16, [f32; 4])],
    pub declaration: Option<&'a str>,
}

/// An `Asm` program: the `.vsh` and `.psh` files read (capped), the constants checked,
/// registered.
pub(super) fn build_asm(
    scene: &mut Scene,
    AsmSource {
        vs,
        ps,
        ps_constants,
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
    let mut pc = [[0.0f32; 4]; crate::ps_asm::isa::CONSTANTS as usize];
    for &(n, v) in ps_constants {
        if n >= crate::ps_asm::isa::CONSTANTS || !v.iter().all(|x| x.is_finite()) {
            return Err(ctx.object_error(
                i,
                "program.ps_constants",
                format!("c{n}: pixel shader registers are c0..=c7 and values finite"),
            ));
        }
        pc[n as usize] = v;
    }
    let read = |rel: &str, what: &str, limit: usize| {
        let path = ctx.path(rel);
        read_text(&path, limit as u64, what)
            .map(|text| (path.display().to_string(), text))
            .map_err(|e| err(format!("cannot read {}: {e}", path.display())))
    };
    let vs_text = vs
        .map(|v| read(v, "vs_1_1 program", crate::vs_asm::MAX_TEXT))
        .transpose()?;
    let ps_text = ps
        .map(|p| read(p, "ps_1_x program", crate::ps_asm::MAX_TEXT))
        .transpose()?;
    let declaration_given = declaration.is_some();
    let field = format!("objects[{i}].program.declaration");
    let declaration = crate::vs_asm::parse_declaration(declaration.unwrap_or(""), &field)
        .map_err(|e| err(e.to_string()))?;
    // errors name the file of the half they are in; the program is named by its files
    let name = [&vs_text, &ps_text]
        .iter()
        .filter_map(|t| t.as_ref().map(|(p, _)| p.as_str()))
        .collect::<Vec<_>>()
        .join(" + ");
    let vs_source = vs_text.as_ref().map(|(_, text)| crate::VsSource {
        text,
        declaration: &declaration,
        constants: &c,
        bindings,
    });
    let ps_source = ps_text.as_ref().map(|(_, text)| crate::PsSource {
        text,
        constants: &pc,
    });
    if vs_source.is_none() && ps_source.is_none() {
        return Err(err("an Asm program names a vs, a ps or both".into()));
    }
    // a half's settings without the half would be silently ignored: refuse them
    let vs_settings = !constants.is_empty() || declaration_given || bindings != Default::default();
    if vs_source.is_none() && vs_settings {
        return Err(err(
            "constants, declaration and bind_* set a vertex shader: this Asm has no vs".into(),
        ));
    }
    if ps_source.is_none() && !ps_constants.is_empty() {
        return Err(ctx.object_error(
            i,
            "program.ps_constants",
            "ps_constants set a pixel shader: this Asm has no ps".into(),
        ));
    }
    let (vs_name, ps_name) = (
        vs_text.as_ref().map_or("", |(p, _)| p.as_str()),
        ps_text.as_ref().map_or("", |(p, _)| p.as_str()),
    );
    scene
        .programs
        .register_assembly_named(&name, (vs_name, ps_name), vs_source, ps_source)
        .map_err(|e| err(e.to_string()))
}
