//! FMU states (FMI 2.0.4 section 2.1.8; docs/fmi.md, "FMU state"): a boxed snapshot behind the opaque
//! fmi2FMUstate pointer, and its serialized form: a header (magic, format version, guid)
//! followed by the snapshot, both encoded with postcard (plain data, f64 as its bits, so a
//! state restored in another process continues bit-for-bit).

use super::instance::Snapshot;
use crate::model::FmuModel;
use serde::{Deserialize, Serialize};

/// First field of every boxed state, checked before the pointer is trusted any further.
pub const STATE_MAGIC: u64 = 0x464c_5841_524d_5354; // "FLXARMST"
/// Bumped whenever the serialized layout of the header or of a model changes incompatibly
/// (6: the instance's last event time, for Model Exchange, and the plant's monitor clock).
pub const FORMAT_VERSION: u32 = 6;
const SERIAL_MAGIC: [u8; 8] = *b"FLXFMU2S";

/// What an fmi2FMUstate points to: a checked header and the snapshot.
#[repr(C)]
pub struct BoxedState<M> {
    /// `STATE_MAGIC`, checked before anything else is read.
    pub magic: u64,
    /// The guid of the FMU that made it (a state of another FMU is refused).
    pub guid: &'static str,
    /// The instance's state.
    pub snapshot: Snapshot<M>,
}

/// Most FMU states the library keeps alive at once, over all instances (each is one snapshot;
/// an importer that never frees its states is refused here rather than by the allocator).
pub const MAX_LIVE_STATES: usize = 100_000;

/// The addresses of the FMU states this library handed out (get or deserialize) and has not
/// freed. A pointer is looked up here before anything is read through it, so a handle an
/// importer gets wrong (a freed state, a state of another library, the state passed where its
/// address belongs) is an error, not a read of memory that is not a state.
static LIVE: std::sync::Mutex<std::collections::BTreeSet<usize>> =
    std::sync::Mutex::new(std::collections::BTreeSet::new());

fn live() -> std::sync::MutexGuard<'static, std::collections::BTreeSet<usize>> {
    LIVE.lock().unwrap_or_else(|p| p.into_inner())
}

/// Whether `p` is a state this library handed out and has not freed.
pub fn is_live(p: usize) -> bool {
    live().contains(&p)
}

/// Records a state handed out; an error when `MAX_LIVE_STATES` are alive already.
pub fn register(p: usize) -> Result<(), String> {
    let mut set = live();
    if set.len() >= MAX_LIVE_STATES {
        return Err(format!(
            "{MAX_LIVE_STATES} FMU states are alive already (MAX_LIVE_STATES): free some first"
        ));
    }
    set.insert(p);
    Ok(())
}

/// Forgets a state being freed; false if it was not alive. The set gives its memory back when
/// it becomes empty (an emptied BTreeSet keeps its root node, which would be lost when the
/// library is unloaded: a static is never dropped).
pub fn unregister(p: usize) -> bool {
    let mut set = live();
    let removed = set.remove(&p);
    if set.is_empty() {
        *set = std::collections::BTreeSet::new();
    }
    removed
}

#[derive(Serialize, Deserialize)]
struct Header {
    magic: [u8; 8],
    format_version: u32,
    guid: String,
}

/// fmi2SerializeFMUstate's bytes: a header (magic, `FORMAT_VERSION`, guid) and the snapshot
/// (postcard).
pub fn serialize<M: FmuModel>(snapshot: &Snapshot<M>) -> Result<Vec<u8>, String> {
    let header = Header {
        magic: SERIAL_MAGIC,
        format_version: FORMAT_VERSION,
        guid: M::DESCRIPTION.guid.to_string(),
    };
    let mut bytes =
        postcard::to_stdvec(&header).map_err(|e| format!("cannot encode the state header: {e}"))?;
    let body =
        postcard::to_stdvec(snapshot).map_err(|e| format!("cannot encode the state: {e}"))?;
    bytes.extend_from_slice(&body);
    Ok(bytes)
}

/// The snapshot of `serialize`'s bytes; bytes of another FMU, format or a truncated copy are an
/// error that says which.
pub fn deserialize<M: FmuModel>(bytes: &[u8]) -> Result<Snapshot<M>, String> {
    let (header, rest): (Header, &[u8]) = postcard::take_from_bytes(bytes)
        .map_err(|e| format!("not a serialized state of this FMU ({e})"))?;
    if header.magic != SERIAL_MAGIC {
        return Err("not a serialized state of this FMU (bad magic)".into());
    }
    if header.guid != M::DESCRIPTION.guid {
        return Err(format!(
            "the state belongs to guid {}, this FMU is {}",
            header.guid,
            M::DESCRIPTION.guid
        ));
    }
    if header.format_version != FORMAT_VERSION {
        return Err(format!(
            "state format version {} is not supported (this FMU reads version {FORMAT_VERSION})",
            header.format_version
        ));
    }
    let (snapshot, tail): (Snapshot<M>, &[u8]) =
        postcard::take_from_bytes(rest).map_err(|e| format!("corrupt serialized state: {e}"))?;
    if !tail.is_empty() {
        return Err(format!(
            "corrupt serialized state: {} trailing bytes",
            tail.len()
        ));
    }
    Ok(snapshot)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A registered state is live until it is unregistered, once. (Addresses 3 and 5: odd,
    /// so no boxed state of another test in this binary can have them.)
    #[test]
    fn a_state_is_live_from_register_to_unregister() {
        assert!(!is_live(3));
        register(3).unwrap();
        register(5).unwrap();
        assert!(is_live(3) && is_live(5));
        assert!(unregister(3));
        assert!(!is_live(3) && is_live(5));
        assert!(!unregister(3), "a second unregister finds nothing");
        assert!(unregister(5));
        assert!(!is_live(5));
    }
}
