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

impl ShaderProgram {
    /// Registers an assembly pair in `library`: a vs_1_1 vertex shader, a ps_1_x pixel
    /// shader, or both; the fixed-function stage stands in for an absent half (see
    /// [`crate::ProgramLibrary::register_assembly`]).
    pub fn assembly(
        library: &mut crate::ProgramLibrary,
        name: &str,
        vs: Option<crate::program_library::VsSource<'_>>,
        ps: Option<crate::program_library::PsSource<'_>>,
    ) -> Result<Self, crate::vs_asm::VsProgramError> {
        library.register_assembly(name, vs, ps)
    }
}

impl Default for ShaderProgram {
    fn default() -> Self {
        Self::FIXED_FUNCTION
    }
}

/// What a program body provides, and so which entry points the engine adds to it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ProgramKind {
    /// Lit by D3D9's fixed-function equations: the body defines
    /// `fn object_surface(input: VertexInput) -> ObjectSurface` (object-space position and
    /// normal) and `fn probe_color1(input: VertexInput, s: ObjectSurface, l: LitVertex) ->
    /// vec4<f32>`; the engine adds `vs_main`/`fs_main` (per vertex and per pixel), the
    /// G-buffer and the probe entry points (`render/shaders/templates/lit*.wgsl`).
    Lit,
    /// Unlit: the body defines `fn unlit_vertex(input: VertexInput) -> UnlitVertex` (clip
    /// position, colour, probe value); the engine adds the entry points
    /// (`render/shaders/templates/unlit*.wgsl`).
    Unlit,
    /// A vertex shader (vs_1_1 assembly, `ProgramLibrary::register_vertex_assembly`): the
    /// body defines `fn shader_vertex(input: VertexInput) -> ShaderVertex` (oPos, oD0, oD1,
    /// oT0..oT7, oFog, oPts); the engine adds the fixed-function pixel stage after it, as
    /// D3D9 does: the texture stages read oT[TEXCOORDINDEX], SPECULARENABLE adds oD1, fog
    /// takes oFog as its factor (`render/shaders/templates/shaded*.wgsl`). Always drawn
    /// per vertex: the lighting mode does not apply.
    VertexShader,
    /// The body defines its own entry points: `vs_main`/`fs_main`, plus
    /// `vs_probe`/`fs_probe` to be probed (user WGSL registered with `register_wgsl`).
    #[default]
    Raw,
}

/// A program's WGSL body. It is appended to the engine's shared interface (bind groups,
/// vertex input, lighting helpers: `render/shaders/interface.wgsl`, `render/shaders/lighting.wgsl`), and
/// followed by its kind's entry points.
#[derive(Clone, Debug)]
pub struct ProgramSource {
    /// Name used in error messages and labels.
    pub name: String,
    /// WGSL source of the program body.
    pub wgsl: String,
    /// What the body provides.
    pub kind: ProgramKind,
    /// The vs_1_1 program it was translated from (`ProgramLibrary::register_vertex_assembly`),
    /// for the f64 interpreter (`reference::vs_interp`).
    pub vertex_asm: Option<std::sync::Arc<crate::vs_asm::VsAsm>>,
    /// The ps_1_x program that replaces the fixed-function texture stages
    /// (`ProgramLibrary::register_assembly`): its translation (`ps_asm::wgsl`) is composed
    /// per variant, after the vertex stage of `kind` (a vertex shader, or the fixed-function
    /// vertex stage of a [`ProgramKind::Lit`] body).
    pub pixel_asm: Option<std::sync::Arc<crate::ps_asm::PsAsm>>,
}
