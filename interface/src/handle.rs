//! Typed handles, one type per kind of thing a model has. A handle is looked up by name once
//! ([`ModelInfo`](crate::ModelInfo)'s `coordinate`, `phase`, …) and checked there, so that
//! nothing in a hot loop compares strings, and an index of one kind cannot be passed where
//! another is meant. A handle is only a place in its list: one from another model is caught
//! where it is out of range ([`ModelError::ForeignHandle`](crate::ModelError)).

macro_rules! handle {
    ($(#[$doc:meta])* $name:ident, $what:literal) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub struct $name(usize);

        impl $name {
            /// What this handle names, for messages.
            pub const KIND: &'static str = $what;

            /// The handle of the item at `index` of its list (a backend describing itself;
            /// users look items up by name).
            pub const fn new(index: usize) -> Self {
                $name(index)
            }

            /// The place of the item in its list, and in every buffer ordered by that list.
            pub const fn index(self) -> usize {
                self.0
            }
        }
    };
}

handle!(
    /// A generalized coordinate: its place in q, q̇ and q̈.
    CoordinateId,
    "coordinate"
);
handle!(
    /// A point of [`ModelInfo::points`](crate::ModelInfo::points): its place among the
    /// point positions and velocities.
    PointId,
    "point"
);
handle!(
    /// An actuator: its column of the input map and its place among the torques.
    ActuatorId,
    "actuator"
);
handle!(
    /// A spring: its place among the spring torques.
    SpringId,
    "spring"
);
handle!(
    /// A contact between a body and the ground.
    ContactId,
    "contact"
);
handle!(
    /// A force element between points of two bodies: its place among the element forces.
    ForceId,
    "force element"
);
handle!(
    /// A loop-closing pin between two bodies, active in every phase.
    LoopId,
    "loop"
);
handle!(
    /// A reaction of one phase: its place among the phase's reactions (the closed-form
    /// reactions and the reactions' block of the mixed system's columns).
    ReactionId,
    "reaction"
);
handle!(
    /// A phase: which contacts are active.
    PhaseId,
    "phase"
);
handle!(
    /// A parameter, given or derived.
    ParameterId,
    "parameter"
);
