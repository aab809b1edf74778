//! `Scene`: the ECS world plus the resources rendering reads.

use glam::Vec4;

use crate::program_library::ProgramLibrary;
use crate::render_states::RenderStates;

/// Elapsed simulation time, seconds, for programs that animate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Time {
    /// Seconds since the scene started (f64 so large times stay exact).
    pub seconds: f64,
    /// Seconds since the previous update.
    pub delta: f64,
}

/// A world of entities (lights, cameras, drawables) and the scene-wide resources.
pub struct Scene {
    /// Entities and their components (`Light`, `Camera`, `Transform`, `Mesh`, `Material`,
    /// `ShaderProgram`).
    pub world: hecs::World,
    /// D3D9 render states.
    pub states: RenderStates,
    /// Colour the target is cleared to (unbounded; saturated when written).
    pub clear_color: Vec4,
    /// Shader programs entities may use.
    pub programs: ProgramLibrary,
    /// Scene time.
    pub time: Time,
}

impl Scene {
    /// An empty scene with D3D9 default states, cleared to black.
    pub fn new() -> Self {
        Self {
            world: hecs::World::new(),
            states: RenderStates::default(),
            clear_color: Vec4::new(0.0, 0.0, 0.0, 1.0),
            programs: ProgramLibrary::new(),
            time: Time::default(),
        }
    }
}

impl Default for Scene {
    fn default() -> Self {
        Self::new()
    }
}
