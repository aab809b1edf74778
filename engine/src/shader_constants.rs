//! `ShaderConstants`: one entity's shader constant registers, as D3D9's
//! `SetVertexShaderConstantF` and `SetPixelShaderConstantF` set them before its draw
//! (game-facing, no wgpu types).
//!
//! A register an entity sets replaces its program's host constant (the value given to
//! `ProgramLibrary::register_vertex_assembly`) for that entity only. The program's `def`s
//! override both (as in D3D9), and so do the engine's bindings (`VsBindings`: the matrices,
//! time, material and light values the engine writes) for the registers they bind.
//! Entities of one program with and without constants batch apart; entities with
//! constants batch together, their values per instance (`vs_constants` in the shader
//! interface). Programs without an assembly half ignore the component.
//!
//! Pixel registers c0..c7 ([`ShaderConstants::set_pixel`]) work the same way for a ps_1_x
//! half: the entity's value replaces the host's (the `constants` of its `PsSource`), a
//! `def` overrides both, and the shader clamps whatever it reads to [-1, 1] (D3D9's
//! ps_1_x constant range, Wine's `constant_clamp_ps_test`): values outside it may be set.
//! The pixel block follows the vertex block in `vs_constants`.

/// Number of vertex-shader constant registers (c0..c95).
pub const REGISTERS: u16 = crate::vs_asm::isa::CONSTANTS;

/// Number of pixel-shader constant registers (c0..c7 in every ps_1_x version).
pub const PIXEL_REGISTERS: u16 = crate::ps_asm::isa::CONSTANTS as u16;

/// A register an entity cannot set.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ConstantError {
    /// Past c95.
    #[error("c{0} is past c95 (vs_1_1 has 96 constant registers)")]
    Register(u16),
    /// A pixel register past c7.
    #[error("pixel c{0} is past c7 (ps_1_x has 8 constant registers)")]
    PixelRegister(u16),
    /// A NaN or infinite component of a pixel register.
    #[error("pixel c{0} is not finite")]
    PixelNotFinite(u16),
    /// A NaN or infinite component.
    #[error("c{0} is not finite")]
    NotFinite(u16),
}

/// An entity's constant registers: `(register, (x, y, z, w))`, sorted by register, each
/// at most once, finite; vertex and pixel registers apart.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ShaderConstants {
    values: Vec<(u16, [f32; 4])>,
    pixel: [Option<[f32; 4]>; PIXEL_REGISTERS as usize],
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

    /// Sets pixel-shader register `register` (0..=7) to `value` (finite; the shader
    /// clamps it to [-1, 1]), replacing an earlier value.
    pub fn set_pixel(&mut self, register: u16, value: [f32; 4]) -> Result<(), ConstantError> {
        let slot = self
            .pixel
            .get_mut(usize::from(register))
            .ok_or(ConstantError::PixelRegister(register))?;
        if !value.iter().all(|x| x.is_finite()) {
            return Err(ConstantError::PixelNotFinite(register));
        }
        *slot = Some(value);
        Ok(())
    }

    /// [`ShaderConstants::set_pixel`], chained.
    pub fn with_pixel(mut self, register: u16, value: [f32; 4]) -> Result<Self, ConstantError> {
        self.set_pixel(register, value)?;
        Ok(self)
    }

    /// The value of pixel register `register`, if set (as set: unclamped).
    pub fn get_pixel(&self, register: u16) -> Option<[f32; 4]> {
        self.pixel.get(usize::from(register)).copied().flatten()
    }

    /// Every set pixel register, in register order.
    pub fn iter_pixel(&self) -> impl Iterator<Item = (u16, [f32; 4])> + '_ {
        (0..PIXEL_REGISTERS).filter_map(|r| self.get_pixel(r).map(|v| (r, v)))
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

    #[test]
    fn pixel_registers_are_apart_checked_and_unclamped() {
        let c = ShaderConstants::new()
            .with(3, [1.0; 4])
            .and_then(|c| c.with_pixel(3, [2.0, -3.0, 0.5, 0.0]))
            .and_then(|c| c.with_pixel(7, [0.0; 4]))
            .unwrap();
        assert_eq!(c.get(3), Some([1.0; 4]));
        assert_eq!(c.get_pixel(3), Some([2.0, -3.0, 0.5, 0.0]));
        assert_eq!(c.get_pixel(0), None);
        assert_eq!(
            c.iter_pixel().map(|(r, _)| r).collect::<Vec<_>>(),
            vec![3, 7]
        );
        assert_eq!(
            ShaderConstants::new().with_pixel(8, [0.0; 4]),
            Err(ConstantError::PixelRegister(8))
        );
        let e = ShaderConstants::new()
            .with_pixel(2, [f32::INFINITY, 0.0, 0.0, 0.0])
            .unwrap_err();
        assert_eq!(e, ConstantError::PixelNotFinite(2));
        assert_eq!(
            ShaderConstants::new()
                .with_pixel(9, [0.0; 4])
                .unwrap_err()
                .to_string(),
            "pixel c9 is past c7 (ps_1_x has 8 constant registers)"
        );
    }
}
