//! `ProgramLibrary`: the programs a scene can draw with (the built-in ones plus user WGSL),
//! each identified by the hash of its source, so a renderer drawing several scenes never
//! mixes up two programs that happen to have the same [`ProgramId`] in different libraries.
//!
//! Registering validates every variant on the CPU with naga (`render::shaders`), so a
//! broken program fails when it is registered, naming its line and column.

use std::hash::{Hash, Hasher};

use crate::error::ShaderError;
use crate::render::shaders;
use crate::shader_program::{ProgramId, ShaderProgram};
pub use crate::shader_program::{ProgramKind, ProgramSource};

/// The identity of a program's source: a 64-bit hash of its WGSL body. Equal bodies have
/// equal hashes in every library, so renderers cache shader modules by it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SourceHash(pub u64);

impl SourceHash {
    /// The hash of a program: its kind and body (equal programs hash equal in every
    /// library).
    pub fn of_program(source: &ProgramSource) -> Self {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        source.kind.hash(&mut h);
        source.wgsl.hash(&mut h);
        // a pixel shader is translated per variant: its program is part of the identity
        if let Some(ps) = &source.pixel_asm {
            format!("{:?}", ps.as_ref()).hash(&mut h);
        }
        Self(h.finish())
    }

    /// The hash of `text` (std's `DefaultHasher`: equal for equal text within one process,
    /// in every library; not for persisting).
    pub fn of(text: &str) -> Self {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        text.hash(&mut h);
        Self(h.finish())
    }
}

/// The vertex half of an assembly pair ([`ProgramLibrary::register_assembly`]).
#[derive(Clone, Copy, Debug)]
pub struct VsSource<'a> {
    /// The vs_1_1 (or DirectX 8 vs.1.1) text.
    pub text: &'a str,
    /// A vs.1.1 program's vertex declaration (empty: the FVF order).
    pub declaration: &'a [crate::vs_asm::Decl],
    /// The host's constants c0..c95 (finite; the `def`s go over them).
    pub constants: &'a [[f32; 4]; crate::vs_asm::isa::CONSTANTS as usize],
    /// The engine's bindings over the constants.
    pub bindings: crate::vs_asm::wgsl::VsBindings,
}

/// The pixel half of an assembly pair ([`ProgramLibrary::register_assembly`]).
#[derive(Clone, Copy, Debug)]
pub struct PsSource<'a> {
    /// The ps_1_1 .. ps_1_4 text.
    pub text: &'a str,
    /// The host's constants c0..c7 (finite; the `def`s go over them; every value is
    /// clamped to [-1, 1] when read, as in D3D9).
    pub constants: &'a [[f32; 4]; crate::ps_asm::isa::CONSTANTS as usize],
}

/// The built-in programs, in [`ProgramId`] order: (name, kind, WGSL body).
const BUILT_INS: [(&str, ProgramKind, &str); 4] = [
    (
        "fixed_function",
        ProgramKind::Lit,
        shaders::FIXED_FUNCTION_WGSL,
    ),
    ("unlit", ProgramKind::Unlit, shaders::UNLIT_WGSL),
    ("ripple", ProgramKind::Unlit, shaders::RIPPLE_WGSL),
    ("water", ProgramKind::Lit, shaders::WATER_WGSL),
];

/// All programs a scene can draw with. Built-ins are always present, at the ids of the
/// [`ShaderProgram`] constants; user programs follow in registration order.
#[derive(Clone, Debug)]
pub struct ProgramLibrary {
    programs: Vec<(ProgramSource, SourceHash)>,
}

impl ProgramLibrary {
    /// A library with the built-in programs.
    pub fn new() -> Self {
        let programs = BUILT_INS
            .iter()
            .map(|(name, kind, wgsl)| {
                let source = ProgramSource {
                    name: (*name).into(),
                    wgsl: (*wgsl).into(),
                    kind: *kind,
                    vertex_asm: None,
                    pixel_asm: None,
                };
                let hash = SourceHash::of_program(&source);
                (source, hash)
            })
            .collect();
        Self { programs }
    }

    /// Registers a custom WGSL program that defines its own entry points
    /// ([`ProgramKind::Raw`]) after validating every variant with naga. Errors name the
    /// program, line and column.
    pub fn register_wgsl(&mut self, name: &str, wgsl: &str) -> Result<ShaderProgram, ShaderError> {
        self.register(name, ProgramKind::Raw, wgsl)
    }

    /// Registers vs_1_1 assembly `text` (named `name` in errors) as a vertex-shader program
    /// ([`ProgramKind::VertexShader`]: the fixed-function pixel stage follows its outputs;
    /// `vs_asm::wgsl`), with the host's `constants` (the program's `def`s over them, each
    /// finite) and the engine's `bindings` over those (within c0..c95, not overlapping).
    pub fn register_vertex_assembly(
        &mut self,
        name: &str,
        text: &str,
        constants: &[[f32; 4]; crate::vs_asm::isa::CONSTANTS as usize],
        bindings: crate::vs_asm::wgsl::VsBindings,
    ) -> Result<ShaderProgram, crate::vs_asm::VsProgramError> {
        self.register_vertex_assembly_declared(name, text, &[], constants, bindings)
    }

    /// [`ProgramLibrary::register_vertex_assembly`] for a DirectX 8 `vs.1.1` program with
    /// its vertex `declaration` (`vs_asm::parse_declaration`; empty: the FVF order).
    pub fn register_vertex_assembly_declared(
        &mut self,
        name: &str,
        text: &str,
        declaration: &[crate::vs_asm::Decl],
        constants: &[[f32; 4]; crate::vs_asm::isa::CONSTANTS as usize],
        bindings: crate::vs_asm::wgsl::VsBindings,
    ) -> Result<ShaderProgram, crate::vs_asm::VsProgramError> {
        self.register_assembly(
            name,
            Some(VsSource {
                text,
                declaration,
                constants,
                bindings,
            }),
            None,
        )
    }

    /// Registers an assembly pair (named `name` in errors): a vs_1_1 vertex shader
    /// ([`ProgramLibrary::register_vertex_assembly_declared`]), a ps_1_x pixel shader
    /// (`ps_asm`: it replaces the texture stages; fog, alpha test and blending follow it),
    /// or both. Without `vs` the fixed-function vertex stage (lighting, texture-coordinate
    /// generation and transforms) feeds the pixel shader; without `ps` the fixed-function
    /// texture stages follow the vertex shader. At least one half is given.
    pub fn register_assembly(
        &mut self,
        name: &str,
        vs: Option<VsSource<'_>>,
        ps: Option<PsSource<'_>>,
    ) -> Result<ShaderProgram, crate::vs_asm::VsProgramError> {
        self.register_assembly_named(name, (name, name), vs, ps)
    }

    /// [`ProgramLibrary::register_assembly`] with each half's own file name in its errors
    /// (`files`: the vertex and the pixel shader's; an empty one is `name`).
    pub fn register_assembly_named(
        &mut self,
        name: &str,
        files: (&str, &str),
        vs: Option<VsSource<'_>>,
        ps: Option<PsSource<'_>>,
    ) -> Result<ShaderProgram, crate::vs_asm::VsProgramError> {
        use crate::vs_asm::VsProgramError;
        let file = |f: &'_ str| {
            if f.is_empty() {
                name.to_string()
            } else {
                f.to_string()
            }
        };
        let pixel_asm = match ps {
            Some(ps) => {
                if let Some(k) = ps
                    .constants
                    .iter()
                    .position(|c| !c.iter().all(|x| x.is_finite()))
                {
                    return Err(VsProgramError::Constants(format!(
                        "pixel shader constant c{k} is not finite"
                    )));
                }
                let program = crate::ps_asm::assemble(ps.text, &file(files.1))?;
                Some(std::sync::Arc::new(crate::ps_asm::PsAsm {
                    program,
                    constants: *ps.constants,
                }))
            }
            None => None,
        };
        let source = match vs {
            Some(vs) => {
                vs.bindings.check().map_err(VsProgramError::Constants)?;
                if let Some(k) = vs
                    .constants
                    .iter()
                    .position(|c| !c.iter().all(|x| x.is_finite()))
                {
                    return Err(VsProgramError::Constants(format!(
                        "constant c{k} is not finite"
                    )));
                }
                let program =
                    crate::vs_asm::assemble_declared(vs.text, &file(files.0), vs.declaration)?;
                let wgsl = crate::vs_asm::wgsl::translate(&program, vs.constants, vs.bindings);
                let asm = crate::vs_asm::VsAsm::new(program, *vs.constants, vs.bindings);
                ProgramSource {
                    name: name.into(),
                    wgsl,
                    kind: ProgramKind::VertexShader,
                    vertex_asm: Some(std::sync::Arc::new(asm)),
                    pixel_asm,
                }
            }
            None if pixel_asm.is_some() => ProgramSource {
                name: name.into(),
                wgsl: shaders::FIXED_FUNCTION_WGSL.into(),
                kind: ProgramKind::Lit,
                vertex_asm: None,
                pixel_asm,
            },
            None => {
                return Err(VsProgramError::Constants(
                    "an assembly program has a vertex shader, a pixel shader or both".into(),
                ))
            }
        };
        Ok(self.register_source(source)?)
    }

    /// Registers a program body of `kind` (a lit or unlit body gets the engine's entry
    /// points) after validating every variant with naga.
    pub fn register(
        &mut self,
        name: &str,
        kind: ProgramKind,
        wgsl: &str,
    ) -> Result<ShaderProgram, ShaderError> {
        self.register_source(ProgramSource {
            name: name.into(),
            wgsl: wgsl.into(),
            kind,
            vertex_asm: None,
            pixel_asm: None,
        })
    }

    /// Registers `source` after validating every variant with naga.
    fn register_source(&mut self, source: ProgramSource) -> Result<ShaderProgram, ShaderError> {
        shaders::validate_program(&source)?;
        let id = ProgramId(self.programs.len() as u32);
        let hash = SourceHash::of_program(&source);
        self.programs.push((source, hash));
        Ok(ShaderProgram(id))
    }

    /// The source of a program, if registered.
    pub fn get(&self, id: ProgramId) -> Option<&ProgramSource> {
        self.programs.get(id.0 as usize).map(|(s, _)| s)
    }

    /// The source hash of a program, if registered.
    pub fn hash(&self, id: ProgramId) -> Option<SourceHash> {
        self.programs.get(id.0 as usize).map(|(_, h)| *h)
    }

    /// The program whose source has this hash, if any.
    pub fn by_hash(&self, hash: SourceHash) -> Option<&ProgramSource> {
        self.programs
            .iter()
            .find(|(_, h)| *h == hash)
            .map(|(s, _)| s)
    }

    /// All registered programs, in id order.
    pub fn iter(&self) -> impl Iterator<Item = (ProgramId, &ProgramSource)> {
        self.programs
            .iter()
            .enumerate()
            .map(|(i, (s, _))| (ProgramId(i as u32), s))
    }
}

impl Default for ProgramLibrary {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_ins_sit_at_their_component_ids() {
        let lib = ProgramLibrary::new();
        for (program, name) in [
            (ShaderProgram::FIXED_FUNCTION, "fixed_function"),
            (ShaderProgram::UNLIT, "unlit"),
            (ShaderProgram::RIPPLE, "ripple"),
            (ShaderProgram::WATER, "water"),
        ] {
            assert_eq!(lib.get(program.0).unwrap().name, name);
            let hash = lib.hash(program.0).unwrap();
            assert_eq!(lib.by_hash(hash).unwrap().name, name);
        }
        assert!(lib.get(ProgramId(4)).is_none());
    }

    #[test]
    fn equal_sources_hash_equal_across_libraries_and_different_ones_do_not() {
        let body = shaders::UNLIT_WGSL;
        let mut a = ProgramLibrary::new();
        let mut b = ProgramLibrary::new();
        let unlit = ProgramKind::Unlit;
        let pa = a.register("mine", unlit, body).unwrap();
        let other = format!("{body}\n// a comment makes it another source\n");
        let pb_other = b.register("theirs", unlit, &other).unwrap();
        let pb = b.register("same", unlit, body).unwrap();
        assert_eq!(pa.0, pb_other.0, "the same id in both libraries");
        assert_ne!(a.hash(pa.0), b.hash(pb_other.0));
        assert_eq!(a.hash(pa.0), b.hash(pb.0));
        // the kind is part of the identity: the same body as a raw program is another one
        assert!(
            b.register("raw", ProgramKind::Raw, body).is_err(),
            "no entry points"
        );
    }
}
