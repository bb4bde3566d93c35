//! The state vector of a simulation, named: every index into it is computed here and nowhere
//! else.
//!
//! `y = [φ | journal x, y, ẋ, ẏ | rotor states (the disk of a Jeffcott rotor) | pad block]`.
//! A rotor of matrices on several bearings has one pad block per bearing, in the order of its
//! bearing nodes; the bearings after the first keep their journal's x, y, ẋ, ẏ (four
//! consecutive states) among the rotor's states, and are described by the views in
//! [`StateLayout::others`].
//! The pad block holds, for every tilting pad, its tilt δ, and its tilt rate δ̇ when the tilt
//! has inertia, then the pivot deflection ξ and its rate when the pivot is flexible. A massless
//! DOF's rate is either solved inside every evaluation from its constraint (the *condensed* form)
//! or kept as an *algebraic* state whose row of the right-hand side is the constraint residual
//! (moment, or radial force minus pivot spring) and whose mass-matrix entry is 0.

use crate::geometry::Bearing;

/// How massless pad DOFs enter the state (see the module docs).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Massless {
    /// Rates solved from their constraints at every evaluation (the default).
    #[default]
    Condensed,
    /// Rates are algebraic states, constraints are residual rows (linearly implicit integrators).
    Algebraic,
}

/// Where one pad's states sit in `y` (absolute indices).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PadSlots {
    pub tilt: Option<usize>,
    pub tilt_rate: Option<usize>,
    pub pivot: Option<usize>,
    pub pivot_rate: Option<usize>,
    /// The tilt (pivot) rate is an algebraic state: its row is the moment (pivot force) residual.
    pub tilt_algebraic: bool,
    pub pivot_algebraic: bool,
}

impl PadSlots {
    /// The tilt rate is constrained (massless tilt): condensed or algebraic.
    pub fn massless_tilt(&self, condensed: bool) -> bool {
        self.tilt.is_some() && (if condensed { self.tilt_rate.is_none() } else { self.tilt_algebraic })
    }
}

/// The named layout of a simulation's state vector.
#[derive(Debug, Clone, PartialEq)]
pub struct StateLayout {
    /// Journal x, y, ẋ, ẏ start here.
    pub journal: usize,
    /// The rotor's own states (after the journal), and how many.
    pub rotor: usize,
    pub rotor_len: usize,
    pub pads: Vec<PadSlots>,
    pub massless: Massless,
    /// The bearings after the first (a rotor of matrices on several bearings): each one's view
    /// of the state vector, its `journal` the start of its journal's x, y, ẋ, ẏ among the rotor
    /// states and its `pads` its own pad block (absolute indices); empty on one bearing.
    pub others: Vec<StateLayout>,
    len: usize,
}

/// Index of the rotor angle φ.
pub const ANGLE: usize = 0;

impl StateLayout {
    /// The layout for a bearing under a rotor with `rotor_len` states of its own, with pad DOFs
    /// (`pad_dofs` false: a model without pad states, the synchronous one).
    pub fn new(b: &Bearing, rotor_len: usize, pad_dofs: bool, massless: Massless) -> Self {
        let journal = 1;
        let rotor = journal + 4;
        let mut n = rotor + rotor_len;
        let mut next = || {
            n += 1;
            Some(n - 1)
        };
        let algebraic = massless == Massless::Algebraic;
        let pads = b
            .pads
            .iter()
            .map(|p| {
                let mut s = PadSlots::default();
                if !pad_dofs || p.fixed {
                    return s;
                }
                s.tilt = next();
                if b.pad_inertia > 0.0 || algebraic {
                    s.tilt_rate = next();
                    s.tilt_algebraic = b.pad_inertia == 0.0;
                }
                if p.pivot.is_some() {
                    s.pivot = next();
                    if b.pad_mass > 0.0 || algebraic {
                        s.pivot_rate = next();
                        s.pivot_algebraic = b.pad_mass == 0.0;
                    }
                }
                s
            })
            .collect();
        StateLayout { journal, rotor, rotor_len, pads, massless, others: Vec::new(), len: n }
    }

    /// Append another bearing's pad block to the state vector, its journal's x, y, ẋ, ẏ at
    /// `journal` (among the rotor states), and keep its view in [`others`](Self::others).
    pub fn add_bearing(&mut self, b: &Bearing, journal: usize, pad_dofs: bool) {
        debug_assert!(journal >= self.rotor && journal + 4 <= self.rotor + self.rotor_len);
        // The bearing's slots as if its block started right after the rotor states, shifted.
        let own = StateLayout::new(b, self.rotor_len, pad_dofs, self.massless);
        let shift = self.len - own.pad_block();
        let moved = |o: Option<usize>| o.map(|i| i + shift);
        let pads: Vec<PadSlots> = own
            .pads
            .iter()
            .map(|s| PadSlots {
                tilt: moved(s.tilt),
                tilt_rate: moved(s.tilt_rate),
                pivot: moved(s.pivot),
                pivot_rate: moved(s.pivot_rate),
                ..*s
            })
            .collect();
        self.len += own.len - own.pad_block();
        let view = StateLayout {
            journal,
            rotor: self.rotor,
            rotor_len: self.rotor_len,
            pads,
            massless: self.massless,
            others: Vec::new(),
            len: self.len,
        };
        self.others.push(view);
        for o in &mut self.others {
            o.len = self.len;
        }
    }

    /// Every bearing's pad slots, the first bearing's first.
    pub fn all_pads(&self) -> impl Iterator<Item = &PadSlots> {
        self.pads.iter().chain(self.others.iter().flat_map(|o| o.pads.iter()))
    }

    /// The number of bearings (1 + the others).
    pub fn bearings(&self) -> usize {
        1 + self.others.len()
    }

    /// Length of the state vector.
    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// First index of the pad block.
    pub fn pad_block(&self) -> usize {
        self.rotor + self.rotor_len
    }

    /// True for rows whose mass-matrix entry is 0 (constraint residuals).
    pub fn algebraic(&self) -> Vec<bool> {
        let mut a = vec![false; self.len];
        for s in self.all_pads() {
            if let (true, Some(i)) = (s.tilt_algebraic, s.tilt_rate) {
                a[i] = true;
            }
            if let (true, Some(i)) = (s.pivot_algebraic, s.pivot_rate) {
                a[i] = true;
            }
        }
        a
    }

    /// True when any row is algebraic.
    pub fn has_algebraic(&self) -> bool {
        self.all_pads().any(|s| s.tilt_algebraic || s.pivot_algebraic)
    }
}
