//! Every WGSL shader in `shaders/` parses and validates with naga (no GPU needed), exactly as
//! the renderer loads it: the shared prelude `common.wgsl` followed by the layer's source.

use std::path::PathBuf;

use dwa_render::{shader_source, COMMON_WGSL, LAYER_SHADERS};

fn validate(name: &str, source: &str) -> Result<(), String> {
    let module = naga::front::wgsl::parse_str(source)
        .map_err(|e| format!("{name}: {}", e.emit_to_string(source)))?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .map_err(|e| format!("{name}: {}", e.emit_to_string(source)))?;
    Ok(())
}

fn shader_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("shaders")
}

#[test]
fn every_shader_file_on_disk_validates() {
    let mut checked = 0;
    let entries = std::fs::read_dir(shader_dir()).expect("shaders/ is part of the repository");
    for entry in entries {
        let path = entry.expect("readable directory entry").path();
        if path.extension().and_then(|e| e.to_str()) != Some("wgsl") {
            continue;
        }
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or_default()
            .to_owned();
        let text = std::fs::read_to_string(&path).expect("readable shader");
        let full = if name == "common.wgsl" {
            text
        } else {
            assert!(
                LAYER_SHADERS.iter().any(|(n, _)| *n == name),
                "{name} is not in LAYER_SHADERS, so the renderer never loads it"
            );
            shader_source(&text)
        };
        if let Err(e) = validate(&name, &full) {
            panic!("{e}");
        }
        checked += 1;
    }
    assert_eq!(
        checked,
        LAYER_SHADERS.len() + 1,
        "every layer shader plus common.wgsl"
    );
}

#[test]
fn every_layer_shader_the_renderer_uses_validates() {
    for (name, source) in LAYER_SHADERS {
        if let Err(e) = validate(name, &shader_source(source)) {
            panic!("{e}");
        }
        let module = naga::front::wgsl::parse_str(&shader_source(source)).expect("parsed above");
        let stages: Vec<_> = module.entry_points.iter().map(|e| e.stage).collect();
        assert!(
            stages.contains(&naga::ShaderStage::Vertex)
                && stages.contains(&naga::ShaderStage::Fragment),
            "{name} needs vs_main and fs_main"
        );
    }
    assert!(validate("common.wgsl", COMMON_WGSL).is_ok());
}

#[test]
fn a_syntax_error_is_caught() {
    let (name, source) = LAYER_SHADERS[0];
    let broken = shader_source(source).replace("textureLoad(", "textureLoadd(");
    let err = validate(name, &broken).expect_err("unknown function must fail");
    assert!(err.contains("textureLoadd"), "{err}");
}

#[test]
fn a_validation_error_is_caught() {
    // Parses fine, but a fragment shader cannot read the vertex index: only the validator
    // knows that.
    let bad = format!(
        "{COMMON_WGSL}\n@fragment fn fs_bad(@builtin(vertex_index) i: u32) -> @location(0) vec4<f32> {{\n  return to_target(vec4<f32>(f32(i)));\n}}\n"
    );
    assert!(
        naga::front::wgsl::parse_str(&bad).is_ok(),
        "the broken shader must parse"
    );
    assert!(validate("bad.wgsl", &bad).is_err());
}
