//! The modelling choices of the breakage step that spec §4 leaves open, each a setting of
//! [`BreakageSettings`](super::BreakageSettings) (TOML `[breakage]`, docs/fragmentation.md has
//! what each does to P, Cu and B_r). The decision itself is always the spec's: a body breaks
//! once P(E_cum) = 1 − exp(−S E_cum d/d_ref) exceeds its strength U.
//!
//! Sources: the Ab-T10 breakage of Narayanan & Whiten (1988) as Rocky DEM implements it
//! ("Tavares" / "Ab-T10" instantaneous breakage: a particle breaks when its accumulated specific
//! energy passes its strength, and the fragments follow the t10–t_n family of the energy that
//! broke it); Vogel & Peukert (2004), the breakage probability
//! P = 1 − exp(−f_Mat x k (W_m,kin − W_m,min)) of one stressing event with energy W_m,kin;
//! Shi & Kojovic (2007), t10 = A {1 − exp[−f_mat x k (E_cs − E_min)]}, the same energy sets
//! P and t10; Barrios, Carvalho & Tavares (2011), the t_n = I_{t10}(α_n, β_n) family and the
//! progeny of repeated (incremental) breakage.

/// Which specific energy sets t10 (and so the progeny) of a breaking body.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum T10Energy {
    /// E_cum at the instant P(E_cum) first exceeds U: the body breaks in that step, with that
    /// energy (Rocky's instantaneous breakage: the fragments replace the parent at the crossing).
    Crossing,
    /// The peak of the stressing event that broke the body: once P(E_cum) > U the breakage is
    /// decided, but the body is replaced only when its specific contact energy e_c starts to
    /// fall (or drops below E_min), with the E_cum accumulated up to that peak. Vogel & Peukert
    /// (2004) and Shi & Kojovic (2007) write P and t10 as functions of the one energy of a
    /// stressing event, its maximum; a body that breaks on the rising flank of a load would
    /// otherwise get the progeny of part of the event only. Default (docs/fragmentation.md).
    #[default]
    EventPeak,
}

/// What becomes of the material finer than the minimum fragment size d_min.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FinesPolicy {
    /// The fines volume is shared out to the fragments (mass and volume of the bodies are
    /// conserved exactly; the gradings then hold no material below d_min). Default (spec §4).
    #[default]
    Absorb,
    /// The fines are booked: every fragment is shrunk about its centroid by the same factor so
    /// the bodies hold (1 − fines fraction) of the parent; the rest is reported as fines mass
    /// (the gradings may count it below d_min or ignore it, `rockfrag analyze --fines`).
    Book,
    /// The fines are made into fragments at the minimum size: the volume F(d_min)·V passing
    /// d_min is cut into ⌊F(d_min) V / v(d_min)⌋ equal targets of size ≥ d_min (the study's "mono-sized
    /// fragments that tend to the minimum acceptable size"); a remainder smaller than one such
    /// fragment is absorbed.
    Fragments,
}

/// How a newborn fragment enters the contacts its parent had (the overlap it is born into).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum NewbornLoading {
    /// The overlap is adopted as if the fragment had been loaded to it: no hysteresis and no
    /// loading work booked, E_cum starts at `inherit_damage` × the parent's. Default.
    #[default]
    Adopt,
    /// The fragment is charged with the loading work of that overlap: each adopted contact
    /// starts with loading work ½ K_nl δ² (the work along the Walton–Braun loading line to the
    /// overlap δ it is born with), and the fragment's E_cum starts at its share of that work
    /// per mass (plus the inherited share of the parent's), its loading peak there: a fragment
    /// born into a loaded contact is as loaded as that contact says, and the rest of the
    /// stressing event adds only what exceeds it.
    Charge,
}

/// Where the Laguerre generators of the fragments are placed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum GeneratorLayout {
    /// Targets smallest first take consecutive volume shells around the contact point that
    /// delivered the most energy: small fragments near it, large ones far (spec §4; the study's
    /// "smallest fragments close to the contact point"). Default.
    #[default]
    Shells,
    /// Every generator is a uniform random point of the parent, whatever its target: no size
    /// gradient (the reference against which the shells' effect is measured).
    Uniform,
}

/// The weights of the Laguerre cells.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CellWeights {
    /// w_k = r_k² of the target's equivalent radius, iterated (w_k += r_k² − r_k,actual²) so the
    /// cell volumes approach the targets: weights grow with the target size and, with the
    /// shell layout, fall towards the contact point where the energy is delivered (spec §4).
    /// Default.
    #[default]
    Targets,
    /// All weights zero: a plain Voronoi tessellation of the generators, cell sizes set by the
    /// generator spacing alone.
    Equal,
}
