//! The handle registry. A handle the host holds is a token, not the address of a Rust
//! object: the registry maps live tokens to their objects, so every call can tell a live
//! handle from a freed one, a foreign pointer, or a handle of another type, without touching
//! the memory the pointer names. Tokens are never reused, so a stale handle cannot alias an
//! object made later at the same address.
//!
//! Objects are shared through `Arc`: a call clones the `Arc` and releases the registry lock
//! before working, so a slow call on one handle never blocks calls on others, and a free
//! racing with a call on another thread only drops the registry's reference.

use super::boundary::{Fail, FfiResult};
use super::status::bxi_status;
use std::any::Any;
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, PoisonError};

/// A Rust object that C sees as the opaque type `C`.
pub(crate) trait Handle: Any + Send + Sync + Sized {
    /// The opaque C type of the handle.
    type C;
    /// Its C name, for messages.
    const C_NAME: &'static str;
}

struct Entry {
    c_name: &'static str,
    object: Arc<dyn Any + Send + Sync>,
}

struct Registry {
    issued: usize,
    live: BTreeMap<usize, Entry>,
}

static REGISTRY: Mutex<Registry> = Mutex::new(Registry {
    issued: 0,
    live: BTreeMap::new(),
});

/// Tokens look like aligned heap addresses well away from NULL, so a host that prints or
/// stores them sees nothing unusual.
const TOKEN_BASE: usize = 0x10_0000;
const TOKEN_STEP: usize = 16;

fn registry() -> std::sync::MutexGuard<'static, Registry> {
    // Every registry operation is a single map insert, lookup or removal, so a panic on
    // another thread can never have left it half-changed.
    REGISTRY.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Registers a new object and returns its handle.
pub(crate) fn insert<T: Handle>(value: T) -> FfiResult<*mut T::C> {
    let mut r = registry();
    let token = r
        .issued
        .checked_add(1)
        .and_then(|n| n.checked_mul(TOKEN_STEP))
        .and_then(|t| t.checked_add(TOKEN_BASE))
        .ok_or_else(|| Fail::new(bxi_status::Internal, "handle tokens exhausted"))?;
    r.issued += 1;
    r.live.insert(
        token,
        Entry {
            c_name: T::C_NAME,
            object: Arc::new(value),
        },
    );
    Ok(token as *mut T::C)
}

/// The live object behind a handle. `param` names the argument in messages.
pub(crate) fn get<T: Handle>(ptr: *const T::C, param: &str) -> FfiResult<Arc<T>> {
    if ptr.is_null() {
        return Err(Fail::null(param));
    }
    let r = registry();
    let entry = r
        .live
        .get(&(ptr as usize))
        .ok_or_else(|| not_live::<T>(ptr, param))?;
    let object = Arc::clone(&entry.object);
    let found = entry.c_name;
    drop(r);
    object.downcast::<T>().map_err(|_| {
        Fail::new(
            bxi_status::InvalidHandle,
            format!("{param} is a {found}, not a {}", T::C_NAME),
        )
    })
}

/// Unregisters a handle; NULL is a no-op. A freed, foreign or mistyped handle is an error
/// and changes nothing.
pub(crate) fn remove<T: Handle>(ptr: *const T::C, param: &str) -> FfiResult<()> {
    if ptr.is_null() {
        return Ok(());
    }
    let mut r = registry();
    let key = ptr as usize;
    match r.live.get(&key) {
        None => Err(not_live::<T>(ptr, param)),
        Some(e) if e.c_name != T::C_NAME => Err(Fail::new(
            bxi_status::InvalidHandle,
            format!("{param} is a {}, not a {}", e.c_name, T::C_NAME),
        )),
        Some(_) => {
            // Dropped outside the lock: freeing a large mesh must not stall other threads.
            let entry = r.live.remove(&key);
            drop(r);
            drop(entry);
            Ok(())
        }
    }
}

fn not_live<T: Handle>(ptr: *const T::C, param: &str) -> Fail {
    Fail::new(
        bxi_status::InvalidHandle,
        format!(
            "{param} ({ptr:p}) is not a live {}: already freed, or not made by boximprint",
            T::C_NAME
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    struct A(u32);
    struct B;
    pub struct a_c;
    pub struct b_c;
    impl Handle for A {
        type C = a_c;
        const C_NAME: &'static str = "a_c";
    }
    impl Handle for B {
        type C = b_c;
        const C_NAME: &'static str = "b_c";
    }

    #[test]
    fn freed_foreign_and_mistyped_handles_are_refused() {
        let a = insert(A(7)).unwrap();
        assert_eq!(get::<A>(a, "a").unwrap().0, 7);
        let as_b = a as *const b_c;
        let e = get::<B>(as_b, "x").err().unwrap();
        assert_eq!(e.status, bxi_status::InvalidHandle);
        assert!(e.message.contains("is a a_c, not a b_c"), "{}", e.message);
        assert!(remove::<B>(as_b, "x").is_err());
        remove::<A>(a, "a").unwrap();
        let e = get::<A>(a, "a").err().unwrap();
        assert!(e.message.contains("already freed"), "{}", e.message);
        assert!(remove::<A>(a, "a").is_err());
        let mut local = 0u8;
        let foreign = (&mut local as *mut u8).cast::<a_c>();
        assert_eq!(
            get::<A>(foreign, "a").err().unwrap().status,
            bxi_status::InvalidHandle
        );
        assert_eq!(
            get::<A>(std::ptr::null(), "a").err().unwrap().status,
            bxi_status::NullPointer
        );
        assert!(remove::<A>(std::ptr::null(), "a").is_ok());
    }

    #[test]
    fn tokens_are_never_reused() {
        let first = insert(A(1)).unwrap();
        remove::<A>(first, "a").unwrap();
        let second = insert(A(2)).unwrap();
        assert_ne!(first, second);
        remove::<A>(second, "a").unwrap();
    }

    #[test]
    fn handles_are_safe_to_use_from_many_threads() {
        let shared = insert(A(5)).unwrap() as usize;
        let workers: Vec<_> = (0..4)
            .map(|t| {
                std::thread::spawn(move || {
                    for i in 0..200u32 {
                        let own = insert(A(t * 1000 + i)).unwrap();
                        assert_eq!(get::<A>(own, "a").unwrap().0, t * 1000 + i);
                        assert_eq!(get::<A>(shared as *const a_c, "a").unwrap().0, 5);
                        remove::<A>(own, "a").unwrap();
                        assert!(get::<A>(own, "a").is_err());
                    }
                })
            })
            .collect();
        for w in workers {
            w.join().unwrap();
        }
        remove::<A>(shared as *const a_c, "a").unwrap();
    }
}
