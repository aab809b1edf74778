//! `ShaderProgram`: which vertex + pixel stage program draws an entity, and the library of
//! programs a scene can use (built-in ones plus user WGSL, validated on the CPU with naga).

use std::collections::HashMap;

use crate::error::ShaderError;
use crate::render::shaders;

/// Identifies a program in a [`ProgramLibrary`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ProgramId(pub u32);

/// The shader-program component. Entities without one use [`ShaderProgram::FIXED_FUNCTION`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ShaderProgram(pub ProgramId);

impl ShaderProgram {
    /// D3D9's fixed-function vertex lighting and default texture stages.
    pub const FIXED_FUNCTION: Self = Self(ProgramId(0));
    /// Unlit vertex colour: colour1 if the mesh has it, else the material's diffuse colour.
    pub const UNLIT: Self = Self(ProgramId(1));
    /// The seed's `Ripple.vsh`, exactly (unlit; see [`crate::water`]).
    pub const RIPPLE: Self = Self(ProgramId(2));
    /// Lit water: damped travelling waves from [`crate::water::WaterWaves`], analytic
    /// normals, D3D9 fixed-function lighting (see [`crate::water`]).
    pub const WATER: Self = Self(ProgramId(3));
}

impl Default for ShaderProgram {
    fn default() -> Self {
        Self::FIXED_FUNCTION
    }
}

/// A program's WGSL body. It is appended to the engine's shared interface (bind groups,
/// vertex input, lighting helpers: `render/interface.wgsl`) and must define `vs_main` and
/// `fs_main` entry points, plus `vs_probe`/`fs_probe` if vertex outputs are to be probed.
#[derive(Clone, Debug)]
pub struct ProgramSource {
    /// Name used in error messages and labels.
    pub name: String,
    /// WGSL source of the program body.
    pub wgsl: String,
}

/// All programs a scene can draw with. Built-ins are always present.
#[derive(Clone, Debug)]
pub struct ProgramLibrary {
    programs: HashMap<ProgramId, ProgramSource>,
    next: u32,
}

impl ProgramLibrary {
    /// A library with the built-in programs.
    pub fn new() -> Self {
        let mut programs = HashMap::new();
        programs.insert(
            ShaderProgram::FIXED_FUNCTION.0,
            ProgramSource {
                name: "fixed_function".into(),
                wgsl: shaders::FIXED_FUNCTION_WGSL.into(),
            },
        );
        programs.insert(
            ShaderProgram::UNLIT.0,
            ProgramSource {
                name: "unlit".into(),
                wgsl: shaders::UNLIT_WGSL.into(),
            },
        );
        programs.insert(
            ShaderProgram::RIPPLE.0,
            ProgramSource {
                name: "ripple".into(),
                wgsl: shaders::RIPPLE_WGSL.into(),
            },
        );
        programs.insert(
            ShaderProgram::WATER.0,
            ProgramSource {
                name: "water".into(),
                wgsl: shaders::WATER_WGSL.into(),
            },
        );
        Self { programs, next: 4 }
    }

    /// Registers a custom WGSL program after validating every variant with naga.
    /// Errors name the program, line and column.
    pub fn register_wgsl(&mut self, name: &str, wgsl: &str) -> Result<ShaderProgram, ShaderError> {
        let source = ProgramSource {
            name: name.into(),
            wgsl: wgsl.into(),
        };
        shaders::validate_program(&source)?;
        let id = ProgramId(self.next);
        self.next += 1;
        self.programs.insert(id, source);
        Ok(ShaderProgram(id))
    }

    /// The source of a program, if registered.
    pub fn get(&self, id: ProgramId) -> Option<&ProgramSource> {
        self.programs.get(&id)
    }

    /// All registered programs.
    pub fn iter(&self) -> impl Iterator<Item = (ProgramId, &ProgramSource)> {
        self.programs.iter().map(|(k, v)| (*k, v))
    }
}

impl Default for ProgramLibrary {
    fn default() -> Self {
        Self::new()
    }
}
