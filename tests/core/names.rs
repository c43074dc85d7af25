//! The names files, flags and links use for each enum are serde's (one
//! table: the enum's derive); `name` and `from_name` read them both ways.

use shlab_core::export::Engine;
use shlab_core::probe::Layout;
use shlab_core::scene::MeshKind;

#[test]
fn every_enum_name_is_serdes_and_reads_back() {
    let layouts: Vec<_> = Layout::ALL.iter().map(|l| l.name()).collect();
    assert_eq!(layouts, ["equirect", "angular", "mirrorball", "hcross", "vcross"]);
    let meshes: Vec<_> = MeshKind::ALL.iter().map(|m| m.name()).collect();
    assert_eq!(meshes, ["sphere", "torus", "plane", "teapot", "objects"]);
    let engines: Vec<_> = Engine::ALL.iter().map(|e| e.name()).collect();
    assert_eq!(engines, ["three", "filament", "babylon", "unity", "physics"]);
    for l in Layout::ALL {
        assert_eq!(Layout::from_name(l.name()), Some(l));
        assert_eq!(serde_json::to_string(&l).ok(), Some(format!("\"{}\"", l.name())), "JSON says the same name");
    }
    for m in MeshKind::ALL {
        assert_eq!(MeshKind::from_name(m.name()), Some(m));
    }
    for e in Engine::ALL {
        assert_eq!(Engine::from_name(e.name()), Some(e));
    }
    for bad in ["", "Equirect", "tea pot", "equirect "] {
        assert_eq!(Layout::from_name(bad), None, "{bad:?} is no layout");
        assert_eq!(MeshKind::from_name(bad), None, "{bad:?} is no mesh");
    }
}
