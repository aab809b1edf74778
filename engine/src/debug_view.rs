//! `DebugView`: what a frame shows instead of (or over) the lit picture, for people writing
//! scenes: camera-space normals and depth, the lights each pixel evaluates, the per-vertex
//! vs per-pixel lighting difference, and the wireframe. Each view is a pass of the frame's
//! render graph (`render::debug`); with [`DebugView::Off`] none of them exists, and a view
//! that does not need the lit picture lets the graph cull the main pass.
//!
//! One table ([`DebugView::TABLE`]) names every view: the viewer's keys, the overlay's list
//! and the command line's `--view` all iterate it.

use std::fmt;
use std::str::FromStr;

/// A debug view of the frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum DebugView {
    /// The frame as lit (no debug pass).
    #[default]
    Off,
    /// Camera-space normals, `n * 0.5 + 0.5` per channel (x right red, y up green, z away
    /// from the camera blue), normalised per pixel; programs that light nothing (unlit,
    /// vertex shaders, raw WGSL) show mid grey.
    Normals,
    /// Camera-space depth: black at the near plane to white at the far plane (and the
    /// background), logarithmic in camera-space z (each doubling of the distance one
    /// equal step; linear for a projection whose near plane is not in front of the
    /// camera), z recovered from the depth buffer's value through the projection.
    Depth,
    /// Lights per pixel after the engine's light culling: of the instance's light list,
    /// those that reach the fragment (directional lights; point and spot lights within
    /// range, spot lights inside phi), as a heat map: black 0, then blue 1, cyan, green,
    /// yellow, red at 8 (D3D9's limit), red to white over 9..16, white past 16. Programs
    /// that light nothing show 0.
    Lights,
    /// The lit picture in per-vertex mode against per-pixel mode: `|a - b| x 8` per channel
    /// of the two 8-bit images (so 1 LSB shows as 8 LSB; identical pixels are black).
    Difference,
    /// Triangle edges over the dimmed lit picture: drawn as lines where the adapter has
    /// `POLYGON_MODE_LINE`, else found as depth and normal discontinuities (an edge
    /// overlay: silhouettes and creases, not every triangle).
    Wireframe,
}

/// One row of [`DebugView::TABLE`].
#[derive(Clone, Copy, Debug)]
pub struct DebugViewInfo {
    /// The view.
    pub view: DebugView,
    /// Its name on the command line and in scripts (`render --view NAME`).
    pub name: &'static str,
    /// The digit key that selects it in the viewer.
    pub key: char,
    /// One line for the overlay and `--help`.
    pub summary: &'static str,
}

impl DebugView {
    /// Every view, in key order.
    pub const TABLE: [DebugViewInfo; 6] = [
        DebugViewInfo {
            view: DebugView::Off,
            name: "lit",
            key: '0',
            summary: "the frame as lit",
        },
        DebugViewInfo {
            view: DebugView::Normals,
            name: "normals",
            key: '1',
            summary: "camera-space normals",
        },
        DebugViewInfo {
            view: DebugView::Depth,
            name: "depth",
            key: '2',
            summary: "camera-space depth, near black to far white (log)",
        },
        DebugViewInfo {
            view: DebugView::Lights,
            name: "lights",
            key: '3',
            summary: "lights reaching each pixel (blue 1, red 8, white 16)",
        },
        DebugViewInfo {
            view: DebugView::Difference,
            name: "difference",
            key: '4',
            summary: "per-vertex vs per-pixel lighting, |a - b| x 8",
        },
        DebugViewInfo {
            view: DebugView::Wireframe,
            name: "wireframe",
            key: '5',
            summary: "triangle edges (or an edge overlay) over the lit frame",
        },
    ];

    /// This view's row of [`DebugView::TABLE`].
    pub fn info(self) -> &'static DebugViewInfo {
        Self::TABLE
            .iter()
            .find(|i| i.view == self)
            .unwrap_or(&Self::TABLE[0])
    }

    /// The view a digit key selects, if any.
    pub fn from_key(key: char) -> Option<DebugView> {
        Self::TABLE.iter().find(|i| i.key == key).map(|i| i.view)
    }

    /// The names `--view` accepts, comma-separated (for messages).
    pub fn names() -> String {
        Self::TABLE
            .iter()
            .map(|i| i.name)
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl fmt::Display for DebugView {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.info().name)
    }
}

impl FromStr for DebugView {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::TABLE
            .iter()
            .find(|i| i.name.eq_ignore_ascii_case(s))
            .map(|i| i.view)
            .ok_or_else(|| {
                format!(
                    "unknown debug view `{s}` (expected one of: {})",
                    Self::names()
                )
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_names_every_view_once_with_distinct_keys() {
        let mut keys: Vec<char> = DebugView::TABLE.iter().map(|i| i.key).collect();
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(keys.len(), DebugView::TABLE.len());
        for info in DebugView::TABLE {
            assert_eq!(info.name.parse::<DebugView>(), Ok(info.view));
            assert_eq!(DebugView::from_key(info.key), Some(info.view));
            assert_eq!(info.view.info().name, info.name);
        }
        let err = "banana".parse::<DebugView>().unwrap_err();
        assert!(err.contains("banana") && err.contains("normals"), "{err}");
    }
}
