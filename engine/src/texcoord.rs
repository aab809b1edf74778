//! D3D9's per-stage texture-coordinate processing (game-facing, no wgpu types): where a
//! stage's coordinates come from (`D3DTSS_TEXCOORDINDEX`'s set index and its `D3DTSS_TCI_*`
//! generation flags) and how they are transformed (`D3DTS_TEXTUREn` and
//! `D3DTSS_TEXTURETRANSFORMFLAGS`). The WGSL is `render/shaders/texcoord.wgsl`, called per
//! stage with its modes as constants (`render::shaders::texturing`); the f64 mirror is
//! `reference::texcoord`.

use glam::Mat4;
use serde::Deserialize;

/// `D3DTSS_TCI_*`: where a stage's texture coordinates come from. Generated coordinates
/// are computed per vertex in camera space (D3D9's fixed function; Wine's and DXVK's
/// vertex pipelines) and enter the texture transform as `(x, y, z, 1)`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
pub enum TexCoordGen {
    /// `D3DTSS_TCI_PASSTHRU` (default): the vertex's texture-coordinate set
    /// `texcoord_index`.
    #[default]
    PassThru,
    /// `D3DTSS_TCI_CAMERASPACENORMAL`: the camera-space vertex normal as lighting sees it
    /// (normalised only with NORMALIZENORMALS).
    CameraSpaceNormal,
    /// `D3DTSS_TCI_CAMERASPACEPOSITION`: the camera-space vertex position.
    CameraSpacePosition,
    /// `D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR`: the view vector reflected about the
    /// camera-space normal (as lighting sees it), `R = I - 2 (N.I) N` with `I` the unit
    /// vector from the eye to the vertex with LOCALVIEWER (D3D9's default), `(0, 0, 1)`
    /// without: the coordinate of a cube environment map. (Wine and DXVK always use the
    /// local viewer here.)
    CameraSpaceReflectionVector,
    /// `D3DTSS_TCI_SPHEREMAP`: the reflection vector mapped onto a sphere map,
    /// `(Rx / m + 1/2, Ry / m + 1/2, 0, 1)` with `m = 2 |R - (0, 0, 1)|` (Wine's form,
    /// which `test_generated_texcoords` confirms).
    SphereMap,
}

impl TexCoordGen {
    /// Every mode, in D3D9's order (`D3DTSS_TCI_*` >> 16 = 0..4).
    pub const ALL: [TexCoordGen; 5] = [
        TexCoordGen::PassThru,
        TexCoordGen::CameraSpaceNormal,
        TexCoordGen::CameraSpacePosition,
        TexCoordGen::CameraSpaceReflectionVector,
        TexCoordGen::SphereMap,
    ];

    /// Its code (0..4, the order of [`TexCoordGen::ALL`], D3D9's `D3DTSS_TCI_*` >> 16).
    pub fn code(self) -> u32 {
        TexCoordGen::ALL
            .iter()
            .position(|m| *m == self)
            .unwrap_or(0) as u32
    }

    /// Whether the coordinates are generated (not read from the vertex).
    pub fn generated(self) -> bool {
        self != TexCoordGen::PassThru
    }
}

/// `D3DTTFF_COUNTn`: how many components of the transformed coordinate the rasteriser
/// passes on. `Disable` and `Count1` apply no matrix (D3D9 on Windows, Wine's
/// `test_texture_transform_flags`): the coordinate passes with its own components.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
pub enum TransformCount {
    /// `D3DTTFF_DISABLE` (default): no transform; the coordinate is used as it is.
    #[default]
    Disable,
    /// `D3DTTFF_COUNT1`.
    Count1,
    /// `D3DTTFF_COUNT2`.
    Count2,
    /// `D3DTTFF_COUNT3`.
    Count3,
    /// `D3DTTFF_COUNT4`.
    Count4,
}

impl TransformCount {
    /// The component count: 0 for `Disable`, else 1..=4 (D3D9's flag value).
    pub fn count(self) -> u32 {
        match self {
            TransformCount::Disable => 0,
            TransformCount::Count1 => 1,
            TransformCount::Count2 => 2,
            TransformCount::Count3 => 3,
            TransformCount::Count4 => 4,
        }
    }
}

/// A stage's texture transform: `D3DTS_TEXTUREn` and `D3DTSS_TEXTURETRANSFORMFLAGS`.
///
/// The matrix is D3D9's row-vector matrix as a glam matrix (column vectors, so
/// `matrix * c` is D3D9's `c * M`; files give `_11.._44` row by row, as every matrix).
/// With COUNT2..4 a coordinate with fewer than 4 components enters it padded as D3D9 pads
/// it: one component as `(u, 1, 0, 0)`, two as `(u, v, 1, 0)` (so a 2D translation is
/// `_31, _32`), three as `(u, v, w, 1)`; generated coordinates as `(x, y, z, 1)`; the
/// components from COUNT on are 0. Without a matrix (DISABLE, COUNT1) the components the
/// coordinate lacks are 0, w included. `projected` (`D3DTTFF_PROJECTED`) divides by the
/// last counted component (without a matrix: the coordinate's last), per pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextureTransform {
    /// `D3DTS_TEXTUREn` (default identity).
    pub matrix: Mat4,
    /// `D3DTTFF_COUNTn` (default `Disable`).
    pub count: TransformCount,
    /// `D3DTTFF_PROJECTED` (default off).
    pub projected: bool,
}

impl Default for TextureTransform {
    fn default() -> Self {
        Self {
            matrix: Mat4::IDENTITY,
            count: TransformCount::Disable,
            projected: false,
        }
    }
}

impl TextureTransform {
    /// `matrix` applied, `count` components passed on, not projected.
    pub fn new(matrix: Mat4, count: TransformCount) -> Self {
        Self {
            matrix,
            count,
            projected: false,
        }
    }

    /// The same transform with `D3DTTFF_PROJECTED`.
    pub fn projected(mut self) -> Self {
        self.projected = true;
        self
    }

    /// `matrix` with D3D9's `D3DTSS_TEXTURETRANSFORMFLAGS` value `flags` as D3D9 draws it:
    /// DISABLE (0) or `D3DTTFF_COUNT1..4` (1..=4), with or without `D3DTTFF_PROJECTED`
    /// (0x100). A value outside that enumeration (0xffffffff, 0xffffff03, 0xfffffeff) draws
    /// like DISABLE with its PROJECTED bit, as Wine's `test_texture_transform_flags` and
    /// `projected_textures_test` record (D3D9 stores such a value; it does not refuse it).
    pub fn from_d3d9_flags(matrix: Mat4, flags: u32) -> Self {
        const PROJECTED: u32 = 0x100;
        let count = match flags & !PROJECTED {
            1 => TransformCount::Count1,
            2 => TransformCount::Count2,
            3 => TransformCount::Count3,
            4 => TransformCount::Count4,
            _ => TransformCount::Disable,
        };
        Self {
            matrix,
            count,
            projected: flags & PROJECTED != 0,
        }
    }

    /// Whether the matrix is applied (COUNT2..4).
    pub fn applies_matrix(&self) -> bool {
        self.count.count() >= 2
    }

    /// Whether the matrix is finite (a non-finite one is refused when drawn or loaded).
    pub fn is_finite(&self) -> bool {
        self.matrix.is_finite()
    }
}

/// A stage's coordinate source and transform together: what the vertex stage computes for
/// the stage (`TextureStage::coords`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageCoords {
    /// `D3DTSS_TCI_*`.
    pub generate: TexCoordGen,
    /// `D3DTS_TEXTUREn` and `D3DTSS_TEXTURETRANSFORMFLAGS`.
    pub transform: TextureTransform,
}

impl StageCoords {
    /// The pipeline code of the stage's coordinate processing: generation mode | count << 3
    /// | projected << 6 (0 for D3D9's defaults: pass-through, no transform).
    pub fn code(&self) -> u8 {
        (self.generate.code()
            | self.transform.count.count() << 3
            | u32::from(self.transform.projected) << 6) as u8
    }
}
