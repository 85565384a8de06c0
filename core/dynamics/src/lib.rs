//! Lander rigid-body dynamics (a pure core crate: no I/O, no clock): a 1 kg, 10 cm cube with a
//! spike at each corner, three orthogonal reaction wheels, a thruster along body +z and a
//! propellant budget, in contact with a [`hopswarm_terrain::Terrain`].
