//! The particle state: positions and velocities in f64 (so a 500 m tank keeps
//! sub-micrometre position increments), density, mass, kind and identity.

use serde::{Deserialize, Serialize};

/// What a particle is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[repr(u8)]
pub enum Kind {
    /// Fluid: integrated in time.
    Fluid = 0,
    /// Fixed wall (dynamic boundary condition, §2.2): density evolves, position fixed.
    Wall = 1,
    /// Body particle: density evolves, position and velocity prescribed (or driven by
    /// the body's generalised coordinates); the fluid force on it is reported.
    Body = 2,
}

impl Kind {
    /// Fluid or boundary?
    pub fn is_fluid(self) -> bool {
        self == Kind::Fluid
    }

    /// From the stored byte.
    pub fn from_u8(v: u8) -> Option<Kind> {
        match v {
            0 => Some(Kind::Fluid),
            1 => Some(Kind::Wall),
            2 => Some(Kind::Body),
            _ => None,
        }
    }
}

/// Marks a particle that is not a body particle in [`Particles::body`].
pub const NOT_BODY: u32 = u32::MAX;

/// All particles, structure of arrays. The order changes (particles are kept sorted by
/// cell); `id` is the stable identity and `body` the index into the body's own arrays.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Particles {
    /// Positions (m).
    pub pos: Vec<[f64; 3]>,
    /// Velocities (m/s).
    pub vel: Vec<[f64; 3]>,
    /// Densities (kg/m³).
    pub rho: Vec<f64>,
    /// Masses (kg).
    pub mass: Vec<f64>,
    /// Kinds.
    pub kind: Vec<Kind>,
    /// Stable identity: the index the particle had when the set was built.
    pub id: Vec<u32>,
    /// Body-local index of body particles, [`NOT_BODY`] for the others.
    pub body: Vec<u32>,
    /// For boundary particles under the modified dynamic boundary condition: the offset
    /// from the particle to its ghost node in the fluid (its mirror image across the
    /// wall surface); zero where the particle has none (fluid, plain DBC).
    pub ghost: Vec<[f64; 3]>,
}

impl Particles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Appends one particle at rest and returns its index.
    pub fn push(&mut self, pos: [f64; 3], rho: f64, mass: f64, kind: Kind) -> usize {
        let i = self.pos.len();
        self.pos.push(pos);
        self.vel.push([0.0; 3]);
        self.rho.push(rho);
        self.mass.push(mass);
        self.kind.push(kind);
        self.id.push(i as u32);
        self.body.push(NOT_BODY);
        self.ghost.push([0.0; 3]);
        i
    }

    /// Number of particles of a kind.
    pub fn count(&self, kind: Kind) -> usize {
        self.kind.iter().filter(|&&k| k == kind).count()
    }

    /// Reorders every array so that new[i] = old[order[i]].
    pub fn permute(&mut self, order: &[u32]) {
        fn apply<T: Copy>(v: &mut Vec<T>, order: &[u32]) {
            let new: Vec<T> = order.iter().map(|&o| v[o as usize]).collect();
            *v = new;
        }
        assert_eq!(order.len(), self.len());
        apply(&mut self.pos, order);
        apply(&mut self.vel, order);
        apply(&mut self.rho, order);
        apply(&mut self.mass, order);
        apply(&mut self.kind, order);
        apply(&mut self.id, order);
        apply(&mut self.body, order);
        apply(&mut self.ghost, order);
    }

    /// Keeps the particles for which `keep(i)` holds, in order, and numbers their
    /// identities afresh (a set being built, e.g. a tank emptied of its fluid).
    pub fn retain(&mut self, keep: impl Fn(usize) -> bool) {
        let order: Vec<usize> = (0..self.len()).filter(|&i| keep(i)).collect();
        fn apply<T: Copy>(v: &mut Vec<T>, order: &[usize]) {
            let new: Vec<T> = order.iter().map(|&o| v[o]).collect();
            *v = new;
        }
        apply(&mut self.pos, &order);
        apply(&mut self.vel, &order);
        apply(&mut self.rho, &order);
        apply(&mut self.mass, &order);
        apply(&mut self.kind, &order);
        apply(&mut self.body, &order);
        apply(&mut self.ghost, &order);
        self.id = (0..order.len() as u32).collect();
    }

    /// The permutation that sorts the particles by `id` (back to build order).
    pub fn id_order(&self) -> Vec<u32> {
        let mut o: Vec<u32> = (0..self.len() as u32).collect();
        o.sort_by_key(|&i| self.id[i as usize]);
        o
    }

    /// Total linear momentum of the fluid particles.
    pub fn fluid_momentum(&self) -> [f64; 3] {
        let mut p = [0.0; 3];
        for i in 0..self.len() {
            if self.kind[i].is_fluid() {
                for (a, v) in p.iter_mut().zip(self.vel[i]) {
                    *a += self.mass[i] * v;
                }
            }
        }
        p
    }

    /// Kinetic energy of the fluid particles.
    pub fn fluid_kinetic_energy(&self) -> f64 {
        (0..self.len())
            .filter(|&i| self.kind[i].is_fluid())
            .map(|i| {
                let v = self.vel[i];
                0.5 * self.mass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
            })
            .sum()
    }
}
