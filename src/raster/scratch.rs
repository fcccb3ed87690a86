//! Memory kept from one draw call to the next. A draw call's triangle setup fills one
//! buffer per chunk of the input (100 MiB or more for a million triangles); allocated
//! afresh each frame, that memory comes back from the system as new zeroed pages, and
//! the page faults cost a tenth of the frame. The frame keeps the buffers instead.

use std::any::Any;

/// Buffers reused between draw calls, one per type (each shader's setup has its own).
#[derive(Default)]
pub struct Scratch {
    pools: Vec<Box<dyn Any + Send + Sync>>,
}

impl Scratch {
    /// The kept `T` (its default the first time), taken out until [`Scratch::give`].
    pub fn take<T: Any + Send + Sync + Default>(&mut self) -> T {
        match self.pools.iter().position(|p| p.is::<T>()) {
            Some(i) => *self.pools.swap_remove(i).downcast::<T>().expect("checked by is"),
            None => T::default(),
        }
    }

    /// Keeps `t` for the next [`Scratch::take`] of its type.
    pub fn give<T: Any + Send + Sync>(&mut self, t: T) {
        self.pools.push(Box::new(t));
    }
}

/// A copy starts empty: the buffers are scratch, not content.
impl Clone for Scratch {
    fn clone(&self) -> Self {
        Scratch::default()
    }
}

impl std::fmt::Debug for Scratch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Scratch({} buffers)", self.pools.len())
    }
}
