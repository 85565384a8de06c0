//! Lander control (a pure core crate: no I/O, no clock): PD attitude control over three
//! reaction wheels, hop and tumble manoeuvre planning, landing and settling detection.
