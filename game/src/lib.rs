//! The sample game *Lighthouse keeper* as a library: its levels and its game logic, for the
//! `game` binary (`main.rs`) and for programs that measure the game's scenes (the peer
//! comparison, `peers/engine`), and the scene viewer (`game view`).

#![warn(missing_docs)]

pub mod glow;
pub mod level;
pub mod lighthouse;
pub mod rng;
pub mod sea;
pub mod sea_asm;
pub mod sky;
pub mod viewer;
