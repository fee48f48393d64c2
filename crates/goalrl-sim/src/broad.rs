//! A broad phase for the stepper: a uniform grid over the arena that marks the cells where no
//! collision and no IR reading can happen, so that [`Simulator::step`](crate::Simulator::step)
//! skips the narrow phase there.
//!
//! **What a cell says.** A cell is *body-free* when a disc of the body's radius centred anywhere
//! in it overlaps no wall, cylinder or enclosure, and *sense-free* when no shape lies within the
//! sensors' reach (the farthest mount plus the longest ray) of anywhere in it. Both come from one
//! number per cell: the arena's clearance at the cell's centre ([`Arena::clearance`], the distance
//! to the nearest surface), which is 1-Lipschitz (a minimum of distances), so a point of the cell
//! is at least `clearance(centre) − half diagonal` from every surface. A margin of 1 µm on top
//! keeps rounding in the narrow phase's own tests from mattering.
//!
//! **Why the results are the same bytes.** In a body-free cell the collision loop's first pass
//! finds no overlap and returns the move unchanged; in a sense-free cell the sensors' cull finds
//! no shape within reach and every ray reads "nothing". The grid only skips work whose outcome it
//! has proved, so every output is byte-identical with and without it (tested over every preset
//! in `sim::tests`).
//!
//! **Why a grid and not a BVH (parry2d's, say).** The question per step is one point in one cell:
//! an index computation and one byte, where a tree query costs a traversal. Measured with
//! `goalrl bench sim --arena open-5m` (AMD EPYC, docs/PERFORMANCE.md): with the grid (and the
//! inlined `floor`/`ceil` of `sim`) a step takes about a fifth less time in the open arena, where
//! the robot is mostly far from the walls. The cells are a body radius across, and at most
//! [`MAX_CELLS`] (larger arenas get larger cells): 18,225 bytes for the 5 m arena, built in about
//! 0.4 ms, which is why built grids are kept by geometry for the process ([`FreeGrid::new`]):
//! a run builds a simulator per trial and per screened goal set.

use std::sync::Arc;

use crate::arena::Arena;
use crate::geometry::Vec2;
use crate::memo::Memo;

/// The most cells a grid has; an arena that would need more gets cells larger than a body radius.
pub const MAX_CELLS: usize = 1 << 18;

/// Slack added to the proved clearance, metres (far above the narrow phase's rounding, far below
/// any distance that matters).
const MARGIN: f64 = 1e-6;

const BODY_FREE: u8 = 1;
const SENSE_FREE: u8 = 2;

/// The grid of free cells (see the module docs). Cheap to clone: the cells are shared.
#[derive(Debug, Clone)]
pub struct FreeGrid {
    pub origin: Vec2,
    pub inv_cell: f64,
    pub nx: usize,
    pub ny: usize,
    pub cells: Arc<[u8]>,
}

/// Grids built so far, by the exact bits of what they were built from ([`key`]); at most 32
/// (more than the arenas of any one run: the reproduction uses five), the oldest dropped first.
static GRIDS: Memo<Vec<u64>, FreeGrid> = Memo::new(32);

/// Everything a grid depends on, as bits: the shapes, the bounds, the body radius and the reach.
/// Equal keys are equal inputs, so a cached grid is the grid [`FreeGrid::build`] would give.
pub fn key(arena: &Arena, body: f64, reach: f64) -> Vec<u64> {
    let (lo, hi) = arena.bounds;
    let mut k = vec![
        body.to_bits(),
        reach.to_bits(),
        lo.x.to_bits(),
        lo.y.to_bits(),
        hi.x.to_bits(),
        hi.y.to_bits(),
    ];
    k.push(arena.segments.len() as u64);
    for sg in &arena.segments {
        k.extend([sg.a.x, sg.a.y, sg.b.x, sg.b.y].map(f64::to_bits));
    }
    for (shapes, tag) in [(&arena.cylinders, 1u64), (&arena.enclosures, 2)] {
        k.push(tag << 32 | shapes.len() as u64);
        for c in shapes {
            k.extend([c.c.x, c.c.y, c.r].map(f64::to_bits));
        }
    }
    k
}

impl FreeGrid {
    /// The grid of `arena` for a body of radius `body` whose sensors reach `reach` from its
    /// centre: from the process's cache when the same geometry was seen before. Every
    /// [`Simulator::new`](crate::Simulator::new) asks for one, and a run builds many simulators
    /// of one arena (a sweep of 2,000 points at one step a trial spent half its time building
    /// the 5 m arena's grid, 0.4 ms each, before the cache).
    pub fn new(arena: &Arena, body: f64, reach: f64) -> Self {
        GRIDS.get_or_make(key(arena, body, reach), || Self::build(arena, body, reach))
    }

    /// The grid, built (see the module docs).
    pub fn build(arena: &Arena, body: f64, reach: f64) -> Self {
        let (lo, hi) = arena.bounds;
        let (w, h) = ((hi.x - lo.x).max(0.0), (hi.y - lo.y).max(0.0));
        let mut cell = body.max(1e-3);
        while (w / cell).ceil() * (h / cell).ceil() > MAX_CELLS as f64 {
            cell *= 2.0;
        }
        let nx = ((w / cell).ceil() as usize).max(1);
        let ny = ((h / cell).ceil() as usize).max(1);
        let half_diag = cell * std::f64::consts::FRAC_1_SQRT_2;
        let mut cells = vec![0u8; nx * ny];
        for j in 0..ny {
            for i in 0..nx {
                let c = Vec2::new(lo.x + (i as f64 + 0.5) * cell, lo.y + (j as f64 + 0.5) * cell);
                // No geometry at all: nothing to hit anywhere (clearance None).
                let free = arena.clearance(c).map_or(f64::INFINITY, |d| d - half_diag - MARGIN);
                let mut flags = 0;
                if free >= body {
                    flags |= BODY_FREE;
                }
                if free >= reach {
                    flags |= SENSE_FREE;
                }
                cells[j * nx + i] = flags;
            }
        }
        FreeGrid {
            origin: lo,
            inv_cell: 1.0 / cell,
            nx,
            ny,
            cells: cells.into(),
        }
    }

    /// A grid that proves nothing (every query says "not free"): the narrow phase everywhere.
    pub fn nothing() -> Self {
        FreeGrid {
            origin: Vec2::new(0.0, 0.0),
            inv_cell: 1.0,
            nx: 0,
            ny: 0,
            cells: Vec::new().into(),
        }
    }

    /// The flags of the cell holding `p`; 0 (nothing proved) outside the grid.
    #[inline(always)]
    pub fn flags(&self, p: Vec2) -> u8 {
        let fx = (p.x - self.origin.x) * self.inv_cell;
        let fy = (p.y - self.origin.y) * self.inv_cell;
        // `!(f >= 0)` also catches NaN.
        if !(fx >= 0.0 && fy >= 0.0) {
            return 0;
        }
        let (i, j) = (fx as usize, fy as usize);
        if i >= self.nx || j >= self.ny {
            return 0;
        }
        self.cells[j * self.nx + i]
    }

    /// Whether the body centred at `p` surely overlaps nothing.
    #[inline(always)]
    pub fn body_free(&self, p: Vec2) -> bool {
        self.flags(p) & BODY_FREE != 0
    }

    /// Whether surely no shape is within the sensors' reach of `p`.
    #[inline(always)]
    pub fn sense_free(&self, p: Vec2) -> bool {
        self.flags(p) & SENSE_FREE != 0
    }

    /// Share of cells marked (body-free, sense-free), for the tests.
    pub fn shares(&self) -> (f64, f64) {
        let n = self.cells.len() as f64;
        let count = |f: u8| self.cells.iter().filter(|&&c| c & f != 0).count() as f64 / n;
        (count(BODY_FREE), count(SENSE_FREE))
    }
}

// The tests of this module: tests/integration/broad.rs.
