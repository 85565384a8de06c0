//! Unit tests: round trips, schema text, `.msg` conformance, hostile input.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use byteorder::BigEndian;
use proptest::prelude::*;

use crate::builtin_interfaces::{Duration, Time};
use crate::diagnostic_msgs::DiagnosticStatus;
use crate::geometry_msgs::{Point, PoseStamped, Quaternion};
use crate::lander_msgs::{Beacon, LanderTick, Mission, RangeReading, SwarmMetrics};
use crate::nav_msgs::Odometry;
use crate::samples::{visit_samples, SampleVisitor};
use crate::schema::{self, SEPARATOR};
use crate::std_msgs::Header;
use crate::visualization_msgs::{Marker, MarkerArray};
use crate::{decode, encode, shape, visit_types, Covariance36, DecodeError, RosMessage, TypeVisitor};

/// Runs `f` on every sample, collecting failures instead of stopping at one.
fn for_each_sample(f: impl FnMut(&'static str, Result<(), String>)) {
    struct V<F>(F);
    impl<F: FnMut(&'static str, Result<(), String>)> SampleVisitor for V<F> {
        fn visit<M: RosMessage>(&mut self, sample: &M) {
            (self.0)(M::ROS_NAME, check_sample(sample));
        }
    }
    visit_samples(&mut V(f));
}

fn check_sample<M: RosMessage>(sample: &M) -> Result<(), String> {
    let bytes = encode(sample);
    if bytes[..4] != [0, 1, 0, 0] {
        return Err(format!("bad header {:02x?}", &bytes[..4]));
    }
    let back: M = decode(&bytes).map_err(|e| e.to_string())?;
    if &back != sample {
        return Err(format!("round trip changed the value: {back:?}"));
    }
    // Big-endian payloads decode to the same value.
    let mut be = vec![0, 0, 0, 0];
    be.extend(cdr_encoding::to_vec::<M, BigEndian>(sample).map_err(|e| e.to_string())?);
    let back_be: M = decode(&be).map_err(|e| format!("big-endian: {e}"))?;
    if &back_be != sample {
        return Err("big-endian round trip changed the value".into());
    }
    // Every proper prefix is rejected without panicking.
    for len in 0..bytes.len() {
        if decode::<M>(&bytes[..len]).is_ok() {
            return Err(format!("truncation to {len} of {} bytes accepted", bytes.len()));
        }
    }
    // Up to 3 bytes of padding are tolerated, more is not.
    let mut padded = bytes.clone();
    padded.extend([0; 3]);
    decode::<M>(&padded).map_err(|e| format!("padded: {e}"))?;
    padded.push(0);
    if decode::<M>(&padded).is_ok() {
        return Err("4 trailing bytes accepted".into());
    }
    // The serialized field shape is exactly the one the .msg describes.
    let got = shape::of_value(sample).map_err(|e| e.to_string())?;
    let want = shape::of_msg(schema::normalize_name(M::ROS_NAME).unwrap().as_str())?;
    if got != want {
        return Err(format!("fields differ from the .msg:\n  rust: {got:?}\n  .msg: {want:?}"));
    }
    Ok(())
}

#[test]
fn every_sample_round_trips_and_matches_its_msg() {
    let mut failures = Vec::new();
    let mut count = 0;
    for_each_sample(|name, result| {
        count += 1;
        if let Err(e) = result {
            failures.push(format!("{name}: {e}"));
        }
    });
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert_eq!(count, schema::registry().len());
}

struct Names(Vec<&'static str>);
impl TypeVisitor for Names {
    fn visit<M: RosMessage>(&mut self) {
        self.0.push(M::ROS_NAME);
    }
}
impl SampleVisitor for Names {
    fn visit<M: RosMessage>(&mut self, _: &M) {
        self.0.push(M::ROS_NAME);
    }
}

#[test]
fn every_type_has_exactly_one_sample() {
    let mut types = Names(Vec::new());
    visit_types(&mut types);
    let mut samples = Names(Vec::new());
    visit_samples(&mut samples);
    let unique: BTreeSet<_> = types.0.iter().collect();
    assert_eq!(unique.len(), types.0.len(), "a type is registered twice");
    let mut a = types.0.clone();
    let mut b = samples.0.clone();
    a.sort();
    b.sort();
    assert_eq!(a, b);
}

#[test]
fn registry_holds_every_msg_file_verbatim() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = BTreeMap::new();
    let add_dir = |files: &mut BTreeMap<String, String>, package: &str, dir: &Path| {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "msg") {
                let name = path.file_stem().unwrap().to_str().unwrap().to_string();
                let text = std::fs::read_to_string(&path).unwrap();
                files.insert(format!("{package}/{name}"), text);
            }
        }
    };
    add_dir(&mut files, "lander_msgs", &root.join("msg"));
    for pkg in std::fs::read_dir(root.join("ros_std")).unwrap() {
        let pkg = pkg.unwrap().path();
        let name = pkg.file_name().unwrap().to_str().unwrap().to_string();
        add_dir(&mut files, &name, &pkg.join("msg"));
        // a service: its request before the `---` line, its response after it
        let Ok(services) = std::fs::read_dir(pkg.join("srv")) else { continue };
        for entry in services {
            let path = entry.unwrap().path();
            let srv = path.file_stem().unwrap().to_str().unwrap().to_string();
            let text = std::fs::read_to_string(&path).unwrap();
            let (request, response) = match text.split_once("\n---\n") {
                Some((rq, rs)) => (format!("{rq}\n"), rs.to_string()),
                None => panic!("{} has no --- line", path.display()),
            };
            files.insert(format!("{name}/{srv}_Request"), request);
            files.insert(format!("{name}/{srv}_Response"), response);
        }
    }
    let registered: BTreeMap<String, String> =
        schema::registry().iter().map(|d| (d.short_name(), d.text.to_string())).collect();
    assert_eq!(files, registered);
}

#[test]
fn cmake_and_package_xml_cover_the_interface_package() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let cmake = std::fs::read_to_string(root.join("CMakeLists.txt")).unwrap();
    let package = std::fs::read_to_string(root.join("package.xml")).unwrap();
    assert!(package.contains("<name>lander_msgs</name>"));
    for def in schema::registry().iter().filter(|d| d.package == "lander_msgs") {
        assert!(
            cmake.contains(&format!("\"msg/{}.msg\"", def.name)),
            "CMakeLists.txt does not list msg/{}.msg",
            def.name
        );
        for dep in schema::parse_def(def).unwrap().dependencies() {
            let pkg = dep.split('/').next().unwrap();
            if pkg != "lander_msgs" {
                assert!(cmake.contains(&format!("find_package({pkg} REQUIRED)")), "{pkg}");
                assert!(package.contains(&format!("<depend>{pkg}</depend>")), "{pkg}");
            }
        }
    }
}

#[test]
fn ros_names_and_package_and_type() {
    assert_eq!(Odometry::ROS_NAME, "nav_msgs/msg/Odometry");
    assert_eq!(Odometry::package_and_type(), ("nav_msgs", "Odometry"));
    assert_eq!(LanderTick::ROS_NAME, "lander_msgs/msg/LanderTick");
    assert_eq!(LanderTick::package_and_type(), ("lander_msgs", "LanderTick"));
    assert_eq!(Marker::package_and_type(), ("visualization_msgs", "Marker"));
}

/// Checks one schema; returns its section names.
fn check_schema<M: RosMessage>() -> Result<Vec<String>, String> {
    let text = M::schema_text();
    if !text.starts_with(M::MSG_TEXT) {
        return Err("does not start with the type's own .msg text".into());
    }
    // Split into sections and check each delimiter and body.
    let mut sections: Vec<(String, String)> = Vec::new();
    let mut current = (schema::normalize_name(M::ROS_NAME).unwrap(), String::new());
    let mut lines = text.split_inclusive('\n').peekable();
    while let Some(line) = lines.next() {
        if line.trim_end_matches('\n').chars().all(|c| c == '=') && line.len() > 3 {
            if line.trim_end() != SEPARATOR || SEPARATOR.len() != 80 {
                return Err(format!("bad separator {line:?}"));
            }
            let next = lines.next().ok_or("separator at the end")?;
            let name = next
                .strip_prefix("MSG: ")
                .ok_or_else(|| format!("separator not followed by 'MSG: ': {next:?}"))?
                .trim_end_matches('\n');
            // rosbag2 puts a newline between a text and the next separator.
            let body = current.1.strip_suffix('\n').ok_or("no newline before a separator")?.to_string();
            sections.push((current.0, body));
            current = (name.to_string(), String::new());
        } else {
            current.1.push_str(line);
        }
    }
    sections.push(current);
    let names: Vec<String> = sections.iter().map(|(n, _)| n.clone()).collect();
    if names != schema::section_names(&text, M::ROS_NAME) {
        return Err("section_names disagrees".into());
    }
    let unique: BTreeSet<&String> = names.iter().collect();
    if unique.len() != names.len() {
        return Err(format!("duplicate sections: {names:?}"));
    }
    for (name, body) in &sections {
        let def = schema::lookup(name).ok_or_else(|| format!("unknown section {name}"))?;
        if body != def.text {
            return Err(format!("section {name} is not its .msg text"));
        }
        for dep in schema::parse_def(def).map_err(|e| e.to_string())?.dependencies() {
            if !unique.contains(&dep) {
                return Err(format!("{name} names {dep}, which the schema lacks"));
            }
        }
    }
    Ok(names)
}

#[test]
fn every_schema_is_complete_and_well_formed() {
    struct V(Vec<String>);
    impl TypeVisitor for V {
        fn visit<M: RosMessage>(&mut self) {
            if let Err(e) = check_schema::<M>() {
                self.0.push(format!("{}: {e}", M::ROS_NAME));
            }
        }
    }
    let mut v = V(Vec::new());
    visit_types(&mut v);
    assert!(v.0.is_empty(), "{}", v.0.join("\n"));
}

#[test]
fn schema_follows_rosbag2_order() {
    // rosbag2: dependencies of each message in sorted order, depth first.
    let names = check_schema::<Odometry>().unwrap();
    assert_eq!(
        names,
        [
            "nav_msgs/Odometry",
            "geometry_msgs/PoseWithCovariance",
            "geometry_msgs/Pose",
            "geometry_msgs/Point",
            "geometry_msgs/Quaternion",
            "geometry_msgs/TwistWithCovariance",
            "geometry_msgs/Twist",
            "geometry_msgs/Vector3",
            "std_msgs/Header",
            "builtin_interfaces/Time",
        ]
    );
    let sep = |name: &str| format!("\n{SEPARATOR}\nMSG: {name}\n");
    let expected = [
        PoseStamped::MSG_TEXT,
        &sep("geometry_msgs/Pose"),
        crate::geometry_msgs::Pose::MSG_TEXT,
        &sep("geometry_msgs/Point"),
        Point::MSG_TEXT,
        &sep("geometry_msgs/Quaternion"),
        Quaternion::MSG_TEXT,
        &sep("std_msgs/Header"),
        Header::MSG_TEXT,
        &sep("builtin_interfaces/Time"),
        Time::MSG_TEXT,
    ]
    .concat();
    assert_eq!(PoseStamped::schema_text(), expected);
    assert_eq!(Time::schema_text(), Time::MSG_TEXT);
    let lander = check_schema::<LanderTick>().unwrap();
    assert_eq!(
        lander,
        [
            "lander_msgs/LanderTick",
            "geometry_msgs/Point",
            "geometry_msgs/Vector3",
            "lander_msgs/Beacon",
            "lander_msgs/DataRecord",
            "lander_msgs/LanderBody",
            "geometry_msgs/Quaternion",
            "lander_msgs/Mission",
            "lander_msgs/RangeReading",
            "std_msgs/Header",
            "builtin_interfaces/Time",
        ]
    );
}

#[test]
fn msg_parser_handles_the_syntax() {
    let text = "# comment\nuint8 A=1 # c\nstring S=x # y\nHeader header\nFoo[] foos\n\
                pkg/Bar[3] bars # trailing\nstring<=5[<=2] names\nfloat64 w 1\n  int32   spaced  \n";
    let parsed = schema::parse_msg(text, "mine", "T").unwrap();
    let fields: Vec<String> = parsed.fields.iter().map(|f| format!("{}{} {}", f.type_name, f.array, f.name)).collect();
    assert_eq!(
        fields,
        [
            "std_msgs/Header header",
            "mine/Foo[] foos",
            "pkg/Bar[3] bars",
            "string[<=2] names",
            "float64 w",
            "int32 spaced",
        ]
    );
    let constants: Vec<(&str, &str)> = parsed.constants.iter().map(|c| (c.name.as_str(), c.value.as_str())).collect();
    assert_eq!(constants, [("A", "1"), ("S", "x # y")]);
    let deps: Vec<String> = parsed.dependencies().into_iter().collect();
    assert_eq!(deps, ["mine/Foo", "pkg/Bar", "std_msgs/Header"]);
    assert!(schema::parse_msg("float64", "p", "T").is_err());
    assert!(schema::parse_msg("float64[x] a", "p", "T").is_err());
    assert!(matches!(schema::full_text("nope/Nothing"), Err(schema::SchemaError::Unknown(_))));
    assert!(matches!(schema::full_text("bad"), Err(schema::SchemaError::BadName(_))));
}

fn assert_constants<M: RosMessage>(rust: &[(&str, i64)]) {
    let def = schema::lookup(M::ROS_NAME).unwrap();
    let parsed = schema::parse_def(def).unwrap();
    let from_msg: BTreeMap<String, i64> =
        parsed.constants.iter().map(|c| (c.name.clone(), c.value.parse().unwrap())).collect();
    let from_rust: BTreeMap<String, i64> = rust.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    assert_eq!(from_rust, from_msg, "constants of {}", M::ROS_NAME);
}

#[test]
fn constants_match_the_msg_files() {
    assert_constants::<Mission>(&[
        ("MODE_NONE", Mission::MODE_NONE.into()),
        ("MODE_COVERAGE", Mission::MODE_COVERAGE.into()),
        ("MODE_RING", Mission::MODE_RING.into()),
        ("MODE_OBSERVE", Mission::MODE_OBSERVE.into()),
    ]);
    assert_constants::<crate::lander_msgs::DataRecord>(&[
        ("KIND_CAMERA", crate::lander_msgs::DataRecord::KIND_CAMERA.into()),
        ("KIND_SEISMIC", crate::lander_msgs::DataRecord::KIND_SEISMIC.into()),
    ]);
    assert_constants::<LanderTick>(&[
        ("TX_NONE", LanderTick::TX_NONE.into()),
        ("TX_DELIVERED", LanderTick::TX_DELIVERED.into()),
        ("TX_FAILED", LanderTick::TX_FAILED.into()),
    ]);
    assert_constants::<crate::lander_msgs::LanderAction>(&[(
        "TO_MOTHERSHIP",
        crate::lander_msgs::LanderAction::TO_MOTHERSHIP.into(),
    )]);
    assert_constants::<RangeReading>(&[
        ("KIND_OBSTACLE", RangeReading::KIND_OBSTACLE.into()),
        ("KIND_WALL", RangeReading::KIND_WALL.into()),
    ]);
    assert_constants::<DiagnosticStatus>(&[
        ("OK", DiagnosticStatus::OK.into()),
        ("WARN", DiagnosticStatus::WARN.into()),
        ("ERROR", DiagnosticStatus::ERROR.into()),
        ("STALE", DiagnosticStatus::STALE.into()),
    ]);
    assert_constants::<Marker>(&[
        ("ARROW", Marker::ARROW.into()),
        ("CUBE", Marker::CUBE.into()),
        ("SPHERE", Marker::SPHERE.into()),
        ("CYLINDER", Marker::CYLINDER.into()),
        ("LINE_STRIP", Marker::LINE_STRIP.into()),
        ("LINE_LIST", Marker::LINE_LIST.into()),
        ("CUBE_LIST", Marker::CUBE_LIST.into()),
        ("SPHERE_LIST", Marker::SPHERE_LIST.into()),
        ("POINTS", Marker::POINTS.into()),
        ("TEXT_VIEW_FACING", Marker::TEXT_VIEW_FACING.into()),
        ("MESH_RESOURCE", Marker::MESH_RESOURCE.into()),
        ("TRIANGLE_LIST", Marker::TRIANGLE_LIST.into()),
        ("ARROW_STRIP", Marker::ARROW_STRIP.into()),
        ("ADD", Marker::ADD.into()),
        ("MODIFY", Marker::MODIFY.into()),
        ("DELETE", Marker::DELETE.into()),
        ("DELETEALL", Marker::DELETEALL.into()),
    ]);
    // Types without constants in their .msg.
    assert_constants::<SwarmMetrics>(&[]);
    assert_constants::<crate::lander_msgs::ImpactEvent>(&[]);
    assert_constants::<crate::lander_msgs::ImpactStatus>(&[]);
    assert_constants::<Beacon>(&[]);
    assert_constants::<crate::lander_msgs::EvaluationWorker>(&[]);
    assert_constants::<crate::lander_msgs::EvaluationRequest>(&[]);
    use crate::lander_msgs::EvaluationReply as R;
    assert_constants::<R>(&[
        ("STATUS_MEASURED", R::STATUS_MEASURED.into()),
        ("STATUS_FAILED", R::STATUS_FAILED.into()),
        ("STATUS_REFUSED", R::STATUS_REFUSED.into()),
    ]);
}

#[test]
fn known_cdr_bytes() {
    let header = Header::new(1_500_000_000, "map");
    assert_eq!(
        encode(&header),
        [
            0, 1, 0, 0, // encapsulation
            1, 0, 0, 0, // sec
            0x00, 0x65, 0xcd, 0x1d, // nanosec = 500_000_000
            4, 0, 0, 0, b'm', b'a', b'p', 0, // string with NUL
        ]
    );
    let beacon = Beacon {
        lander_id: 0x0102,
        position: Point::new(1.0, 2.0, 3.0),
        heading_rad: 0.5,
        degree: 4,
        hops_to_mothership: 0x0305,
    };
    let bytes = encode(&beacon);
    assert_eq!(bytes.len(), 4 + 2 + 6 + 24 + 8 + 2 + 2);
    assert_eq!(bytes[4..12], [2, 1, 0, 0, 0, 0, 0, 0]);
    assert_eq!(bytes[12..20], 1.0f64.to_le_bytes());
    assert_eq!(bytes[44..], [4, 0, 5, 3]);
}

#[test]
fn decode_rejects_bad_headers_and_lengths() {
    assert!(matches!(decode::<Time>(&[]), Err(DecodeError::TooShort(0))));
    assert!(matches!(decode::<Time>(&[0, 1, 0]), Err(DecodeError::TooShort(3))));
    let mut bytes = encode(&Time::from_nanos(5));
    bytes[1] = 0x03; // PL_CDR_LE
    assert!(matches!(decode::<Time>(&bytes), Err(DecodeError::UnsupportedEncoding([0, 3]))));
    // A sequence claiming 4 billion elements fails fast without allocating.
    // (the last field of ImpactStatus is a sequence: its length is the last 4 bytes)
    let mut status = encode(&crate::lander_msgs::ImpactStatus::default());
    let n = status.len();
    status[n - 4..n].copy_from_slice(&u32::MAX.to_le_bytes());
    assert!(matches!(decode::<crate::lander_msgs::ImpactStatus>(&status), Err(DecodeError::Cdr { .. })));
    // A bool that is neither 0 nor 1.
    let mut action = encode(&crate::lander_msgs::MothershipAction::default());
    // encapsulation 4 | sec 4, nanosec 4, frame_id length 4 + NUL 1, pad 3 | step 8 | flag
    let flag = 4 + 16 + 8;
    assert_eq!(action[flag], 0);
    action[flag] = 2;
    assert!(decode::<crate::lander_msgs::MothershipAction>(&action).is_err());
    // Invalid UTF-8 in a string.
    let mut h = encode(&Header::new(0, "ab"));
    let last = h.len() - 2;
    h[last] = 0xff;
    assert!(decode::<Header>(&h).is_err());
}

#[test]
fn time_and_header_helpers() {
    let t = Time::from_nanos(3_000_000_007);
    assert_eq!((t.sec, t.nanosec), (3, 7));
    assert_eq!(t.to_nanos(), 3_000_000_007);
    assert_eq!(Time::from_nanos(u64::MAX).sec, i32::MAX);
    assert_eq!(Time { sec: -1, nanosec: 0 }.to_nanos(), 0);
    assert_eq!(Time::from_nanos(1_500_000_000).as_secs_f64(), 1.5);
    let d = Duration::from_nanos(-1_700_000_000);
    assert_eq!((d.sec, d.nanosec), (-2, 300_000_000));
    assert_eq!(d.to_nanos(), -1_700_000_000);
    assert_eq!(Duration::from(std::time::Duration::from_millis(2500)), Duration { sec: 2, nanosec: 500_000_000 });
    let h = Header::new(2_000_000_001, "map");
    assert_eq!((h.stamp.sec, h.stamp.nanosec, h.frame_id.as_str()), (2, 1, "map"));
    assert_eq!(Quaternion::default(), Quaternion::identity());
    assert_eq!(Quaternion::identity().w, 1.0);
    let q = Quaternion::from_yaw(std::f64::consts::PI);
    assert!((q.z - 1.0).abs() < 1e-12 && q.w.abs() < 1e-12);
    assert!(Covariance36::default().iter().all(|&c| c == 0.0));
    assert_eq!(Mission::default().mode, Mission::MODE_NONE);
    assert_eq!(MarkerArray::default().markers.len(), 0);
}

fn sample_bytes() -> Vec<(&'static str, Vec<u8>)> {
    struct V(Vec<(&'static str, Vec<u8>)>);
    impl SampleVisitor for V {
        fn visit<M: RosMessage>(&mut self, sample: &M) {
            self.0.push((M::ROS_NAME, encode(sample)));
        }
    }
    let mut v = V(Vec::new());
    visit_samples(&mut v);
    v.0
}

/// Decodes `bytes` as every message type; only checks that nothing panics.
fn decode_as_every_type(bytes: &[u8]) {
    struct V<'a>(&'a [u8]);
    impl TypeVisitor for V<'_> {
        fn visit<M: RosMessage>(&mut self) {
            if let Ok(m) = decode::<M>(self.0) {
                // Whatever decodes re-encodes stably (bytes, as NaN != NaN).
                let once = encode(&m);
                let twice = encode(&decode::<M>(&once).expect("re-decode"));
                assert_eq!(once, twice, "{}", M::ROS_NAME);
            }
        }
    }
    visit_types(&mut V(bytes));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn garbage_never_panics(body in proptest::collection::vec(any::<u8>(), 0..200)) {
        let mut bytes = vec![0, 1, 0, 0];
        bytes.extend(&body);
        decode_as_every_type(&bytes);
        decode_as_every_type(&body);
    }

    #[test]
    fn corrupted_samples_never_panic(
        index in any::<prop::sample::Index>(),
        flips in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..6),
    ) {
        let samples = sample_bytes();
        let (_, original) = &samples[index.index(samples.len())];
        let mut bytes = original.clone();
        for (at, value) in flips {
            let i = at.index(bytes.len());
            bytes[i] = value;
        }
        decode_as_every_type(&bytes);
    }
}
