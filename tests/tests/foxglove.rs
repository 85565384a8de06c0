//! Issue 6, Foxglove: a rigid-body run on Castalia records the static scene a 3D view needs
//! (`/tf_static` with `asteroid` under `map`, the shape model as one latched TRIANGLE_LIST marker
//! in `asteroid`) in the same frames as the landers on `/tf`, and the shipped layout
//! (`docs/foxglove/hopswarm.json`) names only panels, topics and fields the recording has.

use hopswarm_asteroid::Polyhedron;
use hopswarm_msgs::tf2_msgs::TFMessage;
use hopswarm_msgs::visualization_msgs::Marker;
use hopswarm_scenario::Scenario;
use hopswarm_terrain::MeshTerrain;
use hopswarm_tests::{domain_for, launch, messages, root, topic_counts, venv_python};
use nalgebra::{Point3, Quaternion, UnitQuaternion, Vector3};
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::process::Command;
use std::sync::Arc;

/// The topic of a Foxglove message path (`/topic.field[0].sub` -> `/topic`) and its first field.
fn split_path(path: &str) -> (&str, Option<&str>) {
    match path.split_once('.') {
        Some((topic, rest)) => (topic, rest.split(['.', '[']).next()),
        None => (path, None),
    }
}

/// Every topic (with the first field it reads, if any) a layout's panels name, checking the
/// layout's structure on the way: the mosaic tree and `configById` name the same panels, all of
/// a type this layout means to use.
fn layout_topics(layout: &serde_json::Value) -> Vec<(String, Option<String>)> {
    let configs = layout["configById"].as_object().expect("configById is an object");
    for key in ["globalVariables", "userNodes", "playbackConfig", "layout"] {
        assert!(layout.get(key).is_some(), "layout has no {key}");
    }
    fn leaves(node: &serde_json::Value, out: &mut BTreeSet<String>) {
        match node {
            serde_json::Value::String(id) => {
                out.insert(id.clone());
            }
            serde_json::Value::Object(split) => {
                assert!(matches!(split["direction"].as_str(), Some("row" | "column")), "split {split:?}");
                leaves(&split["first"], out);
                leaves(&split["second"], out);
            }
            other => panic!("layout node {other}"),
        }
    }
    let mut in_tree = BTreeSet::new();
    leaves(&layout["layout"], &mut in_tree);
    assert_eq!(in_tree, configs.keys().cloned().collect::<BTreeSet<_>>(), "the mosaic shows every configured panel");
    let mut out = Vec::new();
    for (id, config) in configs {
        let kind = id.split_once('!').map(|(k, _)| k).unwrap_or_else(|| panic!("panel id {id} has no type"));
        match kind {
            "3D" => {
                assert_eq!(config["followTf"], "map", "{id}");
                for (topic, settings) in config["topics"].as_object().unwrap() {
                    assert_eq!(settings["visible"], true, "{id}: {topic}");
                    out.push((topic.clone(), None));
                }
            }
            "Plot" => {
                assert_eq!(config["xAxisVal"], "timestamp", "{id}");
                for p in config["paths"].as_array().unwrap() {
                    let (topic, field) = split_path(p["value"].as_str().unwrap());
                    assert_eq!(p["timestampMethod"], "receiveTime", "{id}");
                    out.push((topic.to_string(), Some(field.expect("a plotted path names a field").to_string())));
                }
            }
            "RawMessages" => {
                let (topic, field) = split_path(config["topicPath"].as_str().unwrap());
                out.push((topic.to_string(), field.map(str::to_string)));
            }
            other => panic!("{id}: unexpected panel type {other}"),
        }
    }
    out
}

/// Topic -> (schema name, schema text, channel metadata) of a recording.
fn channels(mcap_path: &Path) -> BTreeMap<String, (String, String, BTreeMap<String, String>)> {
    let bytes = std::fs::read(mcap_path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary section");
    summary
        .channels
        .values()
        .map(|c| {
            let s = c.schema.as_ref().expect("every channel has a schema");
            let text = String::from_utf8(s.data.to_vec()).unwrap();
            (c.topic.clone(), (s.name.clone(), text, c.metadata.clone()))
        })
        .collect()
}

#[test]
fn a_castalia_recording_shows_the_body_under_the_landers_and_the_layout_matches_it() {
    let started = std::time::Instant::now();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let args = ["--landers", "3", "--steps", "20"];
    let out = launch(&root().join("scenarios/castalia.toml"), domain_for("foxglove"), &dir, &args);
    assert!(out.status.success(), "swarm.sh failed ({}):\n{}", out.status, String::from_utf8_lossy(&out.stderr));
    let rec = dir.join("run.mcap");
    let resolved = dir.join("scenario.toml");
    let s = Scenario::from_toml(&std::fs::read_to_string(&resolved).unwrap(), "scenario.toml").unwrap();
    let mesh = hopswarm_terrain_io::load_mesh(&s, &resolved).unwrap().expect("castalia is a mesh terrain");

    // The shape: once, latched, in `asteroid`, three points per face, exactly the model's vertices.
    let counts = topic_counts(&rec);
    assert_eq!(counts.get("/asteroid/mesh"), Some(&1), "{counts:?}");
    assert_eq!(counts.get("/tf_static"), Some(&1), "{counts:?}");
    let recorded = messages(&rec, "/asteroid/mesh");
    let marker: Marker = hopswarm_msgs::decode(&recorded[0].1).unwrap();
    assert_eq!(recorded[0].0, hopswarm_world::SIM_EPOCH_NS, "published at the start of the run");
    assert_eq!(marker.r#type, Marker::TRIANGLE_LIST);
    assert_eq!(marker.action, Marker::ADD);
    assert_eq!(marker.header.frame_id, "asteroid");
    assert_eq!(marker.points.len(), 3 * mesh.faces().len());
    assert_eq!(mesh.faces().len(), 4092, "the Hudson & Ostro model");
    assert!(marker.colors.is_empty() && marker.color.a == 1.0, "one opaque colour for the whole marker");
    for (k, p) in marker.points.iter().enumerate() {
        assert!(p.x.is_finite() && p.y.is_finite() && p.z.is_finite(), "point {k}: {p:?}");
        let v = mesh.triangle(k / 3)[k % 3];
        assert_eq!([p.x, p.y, p.z], v, "point {k} is vertex {} of face {}", k % 3, k / 3);
    }
    let meta = channels(&rec);
    for topic in ["/asteroid/mesh", "/tf_static"] {
        let q = hopswarm_record::QosDesc::from_offered_yaml(&meta[topic].2["offered_qos_profiles"]);
        assert!(q.is_some_and(|q| q.transient_local && q.reliable), "{topic} latched: {q:?}");
    }
    assert_eq!(meta["/asteroid/mesh"].0, "visualization_msgs/msg/Marker");
    assert_eq!(meta["/tf_static"].0, "tf2_msgs/msg/TFMessage");

    // The frames: `asteroid` under `map`, a rigid motion.
    let tf_static: TFMessage = hopswarm_msgs::decode(&messages(&rec, "/tf_static")[0].1).unwrap();
    assert_eq!(tf_static.transforms.len(), 1);
    let t = &tf_static.transforms[0];
    assert_eq!((t.header.frame_id.as_str(), t.child_frame_id.as_str()), ("map", "asteroid"));
    let r = &t.transform.rotation;
    assert!(((r.x * r.x + r.y * r.y + r.z * r.z + r.w * r.w).sqrt() - 1.0).abs() < 1e-12);
    let map_from_asteroid = UnitQuaternion::from_quaternion(Quaternion::new(r.w, r.x, r.y, r.z));
    let tr = &t.transform.translation;
    let translation = Vector3::new(tr.x, tr.y, tr.z);
    // Castalia's centre of mass lies some hundreds of metres below the site
    assert!(translation.norm() > 100.0 && translation.z < 0.0, "map origin at the surface: {translation:?}");

    // Lander 0's first pose on /tf, taken into `asteroid`, is on the recorded surface: both
    // views place it in the same frame.
    let tf: TFMessage = hopswarm_msgs::decode(&messages(&rec, "/tf")[0].1).unwrap();
    let first = &tf.transforms[0];
    assert_eq!((first.header.frame_id.as_str(), first.child_frame_id.as_str()), ("map", "lander_000/base_link"));
    let p = &first.transform.translation;
    let in_asteroid = Point3::from(map_from_asteroid.inverse() * (Vector3::new(p.x, p.y, p.z) - translation));
    // the distance to the shape model (whose vertices the marker equals, checked above), by the
    // terrain's own mesh query (validated against brute force in core/terrain/tests)
    let gravity = Arc::new(Polyhedron::with_codata_g(&mesh, 2100.0).unwrap());
    let terrain = MeshTerrain::new(mesh.clone(), gravity, 0.0).unwrap();
    let distance = terrain.probe_mesh(&in_asteroid, 10.0).map_or(f64::INFINITY, |p| p.distance_m.abs());
    // a standing lander's centre is a spike's length plus half its cube above the ground (0.15 m);
    // 2 m leaves room for a lander deployed onto a boulder, which the mesh does not have
    assert!(distance < 2.0, "lander 0 is {distance} m from the recorded surface");
    eprintln!("lander 0 starts {distance:.3} m from the recorded surface");

    // Foxglove's own decoder (mcap-ros2-support) and rosbags read every message, the new ones too.
    let json = tmp.path().join("decoded.json");
    let py =
        Command::new(venv_python()).arg(root().join("tests/python/check_recording.py")).arg(&rec).arg(&json).output();
    let py = py.unwrap();
    assert!(py.status.success(), "python readers failed:\n{}", String::from_utf8_lossy(&py.stderr));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    for reader in ["mcap_ros2", "rosbags"] {
        let got: BTreeMap<String, u64> = serde_json::from_value(v[reader].clone()).unwrap();
        assert_eq!(got, counts, "{reader} counts differ from the Rust reader's");
    }

    // The layout: valid JSON of the shape Foxglove exports, naming topics and fields that exist.
    let text = std::fs::read_to_string(root().join("docs/foxglove/hopswarm.json")).unwrap();
    let layout: serde_json::Value = serde_json::from_str(&text).expect("the layout is JSON");
    let named = layout_topics(&layout);
    for want in ["/tf", "/asteroid/mesh", "/swarm/markers", "/swarm/metrics", "/lander_000/status", "/lander_000/imu"] {
        assert!(named.iter().any(|(t, _)| t == want), "the layout shows {want}");
    }
    for (topic, field) in &named {
        assert!(counts.contains_key(topic), "the layout names {topic}, which the recording lacks");
        if let Some(field) = field {
            // a field of the message's own definition (the text before the first dependency)
            let schema = &meta[topic].1;
            let own = schema.split("\n====").next().unwrap();
            let declared = own.lines().filter_map(|l| l.split('#').next()?.split_whitespace().nth(1));
            assert!(declared.clone().any(|f| f == field), "{topic} has no field {field}");
        }
    }
    eprintln!("foxglove test: {:.1} s", started.elapsed().as_secs_f64());
}
