//! Vehicle simulator: quarter car, 15-DOF lateral vehicle, track, ride comfort, closed loop.
