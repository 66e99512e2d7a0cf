//! What a segment watches: every event the integrator is given is tagged with its meaning, so
//! the flight reads what stopped a segment from the tag, never from the event's position.

use ode::{Direction, Event, EventFunction};

use crate::guidance::{FlightContext, Guidance};
use crate::state::State;

/// One watched event of a segment (or, for `EndTime`, the end condition's time).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Watch {
    /// The burning stage reached its burnout mass.
    Burnout,
    /// The vehicle reached the surface (altitude 0) going down.
    Impact,
    /// The end condition's altitude was crossed, either way.
    EndAltitude,
    /// The end condition's time was reached.
    EndTime,
    /// Event `i` of the stage's guidance law.
    Guidance(usize),
    /// The next engine failure of the stage's schedule.
    EngineOut,
    /// The next drop of the stage (a booster group's separation, a jettison).
    Drop,
    /// The next corner of a booster's thrust curve.
    Corner,
    /// A rigid body's attitude error reached the controller's limit.
    AttitudeLost,
    /// A discontinuity of the atmosphere model, crossed rising (the layer above) or falling
    /// (the layer below). It does not end the segment: the flight continues in the next
    /// layer.
    AirLayer {
        boundary_m: f64,
        direction: Direction,
    },
}

/// What ended a segment: one of its watched events, or its own end time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum SegmentStop {
    Watched(Watch),
    /// The segment's own end time (a coast's) was reached.
    Elapsed,
}

/// An event closure over the state.
pub(super) struct StateEvent<F: Fn(f64, &State) -> f64>(pub F);

impl<F: Fn(f64, &State) -> f64, const N: usize> EventFunction<N> for StateEvent<F> {
    fn value(&self, t: f64, y: &[f64; N]) -> f64 {
        (self.0)(t, &State::from_vector(y))
    }
}

/// An event closure over the whole integrated vector (what needs the attitude).
pub(super) struct VectorEvent<F>(pub F);

impl<F: Fn(f64, &[f64; N]) -> f64, const N: usize> EventFunction<N> for VectorEvent<F> {
    fn value(&self, t: f64, y: &[f64; N]) -> f64 {
        (self.0)(t, y)
    }
}

/// Event `index` of a guidance law in its current mode (value
/// [`Guidance::event_value`](crate::guidance::Guidance::event_value)).
pub(super) struct LawEvent<'l> {
    pub law: &'l dyn Guidance,
    pub ctx: &'l FlightContext<'l>,
    pub index: usize,
}

impl<const N: usize> EventFunction<N> for LawEvent<'_> {
    fn value(&self, t: f64, y: &[f64; N]) -> f64 {
        self.law
            .event_value(self.index, t, &State::from_vector(y), self.ctx)
    }
}

/// A clock event, t − t_c (crossed rising at `t_c`).
pub(super) struct ClockEvent(pub f64);

impl<const N: usize> EventFunction<N> for ClockEvent {
    fn value(&self, t: f64, _: &[f64; N]) -> f64 {
        t - self.0
    }
}

/// What a segment watches besides burnout, impact and the end conditions, as data (the
/// integration builds the events, all in one table per integrator call): the law's events
/// (`Watch::Guidance(i)` for `law[i]`, crossing in `directions[i]`), the next time events of
/// the stage's schedules (`EngineOut`, `Drop`, `Corner` at their mission times, in that order)
/// and a rigid body's attitude-error limit (rad).
#[derive(Default)]
pub(super) struct Own<'e, 'l> {
    pub law: &'e [LawEvent<'l>],
    pub directions: &'e [Direction],
    pub clocks: [Option<(Watch, f64)>; 3],
    pub attitude_limit_rad: Option<f64>,
}

/// A terminal event of `function` crossing zero in `direction`.
pub(super) fn terminal<'a, const N: usize>(
    function: &'a dyn EventFunction<N>,
    direction: Direction,
) -> Event<'a, N> {
    Event {
        function,
        direction,
        terminal: true,
    }
}

/// The discontinuity altitudes of the atmosphere, when the air is in the equations of motion,
/// and the layer between them the vehicle is in. Each segment watches the two boundaries of
/// its layer (rising through the upper, falling through the lower) and continues in the next
/// layer when one is crossed, so no step straddles a jump of density or pressure. The layer
/// is tracked by crossings, not recomputed from the altitude, so a state located a rounding
/// error on the near side of a boundary does not fire it again.
pub(super) struct AtmosphereLayers {
    boundaries_m: Vec<f64>,
    /// Number of boundaries below the vehicle.
    layer: usize,
}

impl AtmosphereLayers {
    pub(super) fn new(boundaries_m: Vec<f64>, altitude_m: f64) -> AtmosphereLayers {
        let layer = boundaries_m.partition_point(|&b| b <= altitude_m);
        AtmosphereLayers {
            boundaries_m,
            layer,
        }
    }

    /// The boundary below (crossed falling) and above (crossed rising) the current layer, as
    /// the watches a segment adds.
    pub(super) fn watches(&self) -> [Option<Watch>; 2] {
        let below = self.layer.checked_sub(1).map(|i| self.boundaries_m[i]);
        let above = self.boundaries_m.get(self.layer).copied();
        [
            below.map(|boundary_m| Watch::AirLayer {
                boundary_m,
                direction: Direction::Falling,
            }),
            above.map(|boundary_m| Watch::AirLayer {
                boundary_m,
                direction: Direction::Rising,
            }),
        ]
    }

    /// The vehicle crossed a boundary of its layer going `direction`.
    pub(super) fn cross(&mut self, direction: Direction) {
        match direction {
            Direction::Falling => self.layer -= 1,
            Direction::Rising | Direction::Either => self.layer += 1,
        }
    }
}
