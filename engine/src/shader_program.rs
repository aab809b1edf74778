//! `ShaderProgram`: which vertex + pixel stage program draws an entity (a plain component;
//! the programs themselves live in the scene's [`crate::ProgramLibrary`]).

/// Identifies a program in one scene's [`crate::ProgramLibrary`] (ids are per library).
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
