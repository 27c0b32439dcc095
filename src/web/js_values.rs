//! JavaScript values in and out: the API's arguments checked and read, plain objects and
//! arrays written.

use glam::{Vec2, Vec3};
use wasm_bindgen::prelude::*;

use super::errors::js_error;

/// Reads `[x, y, z]` (an array or typed array of three finite numbers) named `name`.
pub(crate) fn vec3_arg(value: &JsValue, name: &str) -> Result<Vec3, JsValue> {
    let shape = || {
        js_error(format!(
            "{name} must be an array of three numbers [x, y, z]"
        ))
    };
    if !value.is_object() {
        return Err(shape());
    }
    let length = js_sys::Reflect::get(value, &"length".into())
        .ok()
        .and_then(|l| l.as_f64());
    if length != Some(3.0) {
        return Err(shape());
    }
    let mut out = [0.0f32; 3];
    for (i, slot) in out.iter_mut().enumerate() {
        let item = js_sys::Reflect::get_u32(value, i as u32).unwrap_or(JsValue::UNDEFINED);
        let number = item
            .as_f64()
            .ok_or_else(|| js_error(format!("{name}[{i}] is not a number")))?;
        let single = number as f32;
        if !number.is_finite() || !single.is_finite() {
            return Err(js_error(format!(
                "{name}[{i}] is {number}, not a finite number"
            )));
        }
        *slot = single;
    }
    Ok(Vec3::from_array(out))
}

/// Sets `object[key] = value` (on a plain object just made, which cannot fail).
pub fn set_field(object: &js_sys::Object, key: &str, value: impl Into<JsValue>) {
    let _ = js_sys::Reflect::set(object, &key.into(), &value.into());
}

pub(crate) fn vec_to_js(values: impl IntoIterator<Item = f32>) -> js_sys::Array {
    values
        .into_iter()
        .map(|v| JsValue::from(v as f64))
        .collect()
}

pub(crate) fn points_to_js(points: &[Vec2]) -> js_sys::Array {
    points
        .iter()
        .map(|p| JsValue::from(vec_to_js([p.x, p.y])))
        .collect()
}
