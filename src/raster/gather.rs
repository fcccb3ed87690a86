//! The covered pixels of narrow spans, gathered across a tile's triangles and shaded
//! [`LANES`] at a time ([`TriangleShader::GATHER`]). A million-triangle mesh's triangles
//! are a pixel or two across: one triangle's row would fill one lane of a group, but
//! pixels of neighbouring triangles fill them all.
//!
//! Each gathered pixel's depth is written when it passes the depth test, its colour when
//! its group is shaded, in the order the pixels were gathered: a later, nearer pixel at the
//! same place is gathered after the one it hides, so its colour is written last. Pixels the
//! wide path writes directly would break that order, so the groups are shaded before a
//! triangle takes that path, and at the end of the tile.

use super::{Tile, TriangleShader};
use crate::simd::LANES;

/// Up to [`LANES`] gathered pixels of one tile: where each lies in the tile, and its
/// triangle's setup and cursor.
pub(super) struct Gathered<'a, S: TriangleShader> {
    pixels: Vec<usize>,
    inputs: Vec<(&'a S::Setup, S::Cursor)>,
}

impl<'a, S: TriangleShader> Gathered<'a, S> {
    /// An empty group.
    pub fn new() -> Self {
        Gathered { pixels: Vec::with_capacity(LANES), inputs: Vec::with_capacity(LANES) }
    }

    /// Gathers pixel `i` of `tile` at depth `z` (which it has passed), shading the group
    /// once it is full.
    #[inline(always)]
    pub fn push(
        &mut self,
        tile: &mut Tile,
        shader: &S,
        (i, z): (usize, f32),
        input: (&'a S::Setup, S::Cursor),
    ) {
        tile.depth[i] = z;
        self.pixels.push(i);
        self.inputs.push(input);
        if self.pixels.len() == LANES {
            self.shade_group(tile, shader);
        }
    }

    /// Shades the pixels gathered so far and writes their colours, in gathering order.
    #[inline(always)]
    pub fn shade(&mut self, tile: &mut Tile, shader: &S) {
        if !self.pixels.is_empty() {
            self.shade_group(tile, shader);
        }
    }

    /// [`Gathered::shade`] of a group of at least one pixel.
    #[inline(never)]
    fn shade_group(&mut self, tile: &mut Tile, shader: &S) {
        let colours = shader.shade_gathered(&self.inputs).to_lanes();
        for (&i, colour) in self.pixels.iter().zip(colours) {
            tile.color[i] = colour;
        }
        self.pixels.clear();
        self.inputs.clear();
    }
}
