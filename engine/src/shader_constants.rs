//! `ShaderConstants`: one entity's vertex-shader constant registers, as D3D9's
//! `SetVertexShaderConstantF` sets them before its draw (game-facing, no wgpu types).
//!
//! A register an entity sets replaces its program's host constant (the value given to
//! `ProgramLibrary::register_vertex_assembly`) for that entity only. The program's `def`s
//! override both (as in D3D9), and so do the engine's bindings (`VsBindings`: the matrices,
//! time, material and light values the engine writes) for the registers they bind.
//! Entities of one program with and without constants batch apart; entities with
//! constants batch together, their values per instance (`vs_constants` in the shader
//! interface). Programs that are not vertex shaders ignore the component.

/// Number of vertex-shader constant registers (c0..c95).
pub const REGISTERS: u16 = crate::vs_asm::isa::CONSTANTS;

/// A register an entity cannot set.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ConstantError {
    /// Past c95.
    #[error("c{0} is past c95 (vs_1_1 has 96 constant registers)")]
    Register(u16),
    /// A NaN or infinite component.
    #[error("c{0} is not finite")]
    NotFinite(u16),
}

/// An entity's constant registers: `(register, (x, y, z, w))`, sorted by register, each
/// at most once, finite.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ShaderConstants {
    values: Vec<(u16, [f32; 4])>,
}

impl ShaderConstants {
    /// No registers set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets register `register` (0..=95) to `value` (finite), replacing an earlier value.
    pub fn set(&mut self, register: u16, value: [f32; 4]) -> Result<(), ConstantError> {
        if register >= REGISTERS {
            return Err(ConstantError::Register(register));
        }
        if !value.iter().all(|x| x.is_finite()) {
            return Err(ConstantError::NotFinite(register));
        }
        match self.values.binary_search_by_key(&register, |(r, _)| *r) {
            Ok(k) => self.values[k].1 = value,
            Err(k) => self.values.insert(k, (register, value)),
        }
        Ok(())
    }

    /// [`ShaderConstants::set`], chained.
    pub fn with(mut self, register: u16, value: [f32; 4]) -> Result<Self, ConstantError> {
        self.set(register, value)?;
        Ok(self)
    }

    /// Registers `values` in order (later ones win).
    pub fn from_values(values: &[(u16, [f32; 4])]) -> Result<Self, ConstantError> {
        let mut out = Self::new();
        for &(r, v) in values {
            out.set(r, v)?;
        }
        Ok(out)
    }

    /// The value of `register`, if set.
    pub fn get(&self, register: u16) -> Option<[f32; 4]> {
        self.values
            .binary_search_by_key(&register, |(r, _)| *r)
            .ok()
            .map(|k| self.values[k].1)
    }

    /// Every set register, in register order.
    pub fn iter(&self) -> impl Iterator<Item = (u16, [f32; 4])> + '_ {
        self.values.iter().copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn registers_are_checked_sorted_and_replaced() {
        let c =
            ShaderConstants::from_values(&[(9, [1.0; 4]), (2, [2.0; 4]), (9, [3.0; 4])]).unwrap();
        assert_eq!(
            c.iter().collect::<Vec<_>>(),
            vec![(2, [2.0; 4]), (9, [3.0; 4])]
        );
        assert_eq!(c.get(9), Some([3.0; 4]));
        assert_eq!(c.get(3), None);
        assert_eq!(
            ShaderConstants::new().with(96, [0.0; 4]),
            Err(ConstantError::Register(96))
        );
        let e = ShaderConstants::new()
            .with(5, [0.0, f32::NAN, 0.0, 0.0])
            .unwrap_err();
        assert_eq!(e.to_string(), "c5 is not finite");
    }
}
