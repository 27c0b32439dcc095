//! The scene parser under arbitrary input: it never panics, and whatever it accepts is valid
//! (finite, in range) and generates finite meshes.
#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use serde_json::Value;
use video_reflection::Scene;

/// Paths of the default scene's leaves, to mutate one of them.
fn leaves(value: &Value, path: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    match value {
        Value::Object(map) => {
            for (k, v) in map {
                path.push(k.clone());
                leaves(v, path, out);
                path.pop();
            }
        }
        Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                path.push(i.to_string());
                leaves(v, path, out);
                path.pop();
            }
        }
        _ => out.push(path.clone()),
    }
}

fn set(value: &mut Value, path: &[String], new: Value) {
    let mut node = value;
    for key in path {
        node = match node {
            Value::Object(map) => map.get_mut(key).unwrap(),
            Value::Array(items) => &mut items[key.parse::<usize>().unwrap()],
            _ => unreachable!(),
        };
    }
    *node = new;
}

fn json_value() -> impl Strategy<Value = Value> {
    prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        any::<f64>()
            .prop_map(|f| serde_json::Number::from_f64(f).map_or(Value::Null, Value::Number)),
        prop_oneof![
            Just(0.0),
            Just(-1.0),
            Just(1e39),
            Just(-1e39),
            Just(1e-45),
            Just(4e9)
        ]
        .prop_map(|f: f64| Value::Number(serde_json::Number::from_f64(f).unwrap())),
        any::<i64>().prop_map(|i| Value::Number(i.into())),
        ".{0,8}".prop_map(Value::String),
        Just(Value::Array(vec![])),
        Just(serde_json::json!({"unexpected": 1})),
    ]
}

fn accepted_scene_is_sound(scene: &Scene) -> Result<(), TestCaseError> {
    prop_assert!(scene.validate().is_ok());
    // Budgets up to the maximum are allowed; generating millions of vertices per case is slow.
    if scene.vertex_budget <= 50_000 {
        let meshes = scene.meshes();
        prop_assert!(meshes.solids.vertices.iter().all(|v| v
            .position
            .iter()
            .chain(&v.normal)
            .all(|c| c.is_finite())));
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        if let Ok(scene) = Scene::from_json(&String::from_utf8_lossy(&bytes)) {
            accepted_scene_is_sound(&scene)?;
        }
    }

    #[test]
    fn one_mutated_field_is_accepted_soundly_or_refused_by_name(index in any::<prop::sample::Index>(), new in json_value()) {
        let mut value: Value = serde_json::from_str(&Scene::default().to_json_pretty()).unwrap();
        let mut paths = Vec::new();
        leaves(&value, &mut Vec::new(), &mut paths);
        let path = index.get(&paths).clone();
        set(&mut value, &path, new);
        match Scene::from_json(&value.to_string()) {
            Ok(scene) => accepted_scene_is_sound(&scene).map_err(|e| TestCaseError::fail(format!("{path:?}: {e}")))?,
            Err(error) => {
                // The message names the field (its top-level part at least).
                let message = error.to_string();
                prop_assert!(message.contains(path[0].as_str()), "{message:?} does not name {path:?}");
            }
        }
    }
}
