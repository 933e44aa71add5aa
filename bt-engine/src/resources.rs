//! Typed resources: how nodes reach the outside world (a robot, a perception source, test
//! counters) without the engine knowing their types — as bevy's resources.

use std::any::{Any, TypeId, type_name};
use std::collections::HashMap;

/// A map from type to one value of that type.
#[derive(Default)]
pub struct Resources {
    map: HashMap<TypeId, (Box<dyn Any + Send>, &'static str)>,
}

impl Resources {
    /// An empty map.
    pub fn new() -> Self {
        Self::default()
    }

    /// Inserts (or replaces) the resource of type `T`.
    pub fn insert<T: Any + Send>(&mut self, value: T) {
        self.map
            .insert(TypeId::of::<T>(), (Box::new(value), type_name::<T>()));
    }

    /// The resource of type `T`, if present.
    pub fn get<T: Any + Send>(&self) -> Option<&T> {
        self.map.get(&TypeId::of::<T>())?.0.downcast_ref()
    }

    /// The resource of type `T`, mutably, if present.
    pub fn get_mut<T: Any + Send>(&mut self) -> Option<&mut T> {
        self.map.get_mut(&TypeId::of::<T>())?.0.downcast_mut()
    }

    /// The resource of type `T`, inserting `T::default()` first if missing.
    pub fn get_or_default<T: Any + Send + Default>(&mut self) -> &mut T {
        let entry = self
            .map
            .entry(TypeId::of::<T>())
            .or_insert_with(|| (Box::new(T::default()), type_name::<T>()));
        match entry.0.downcast_mut() {
            Some(v) => v,
            // The key is T's TypeId, so the box always holds a T.
            None => unreachable!("resource map entry of the wrong type"),
        }
    }

    /// Removes and returns the resource of type `T`.
    pub fn remove<T: Any + Send>(&mut self) -> Option<T> {
        let (b, _) = self.map.remove(&TypeId::of::<T>())?;
        b.downcast().ok().map(|b| *b)
    }

    /// Whether a resource with this type id is present.
    pub fn contains_id(&self, id: TypeId) -> bool {
        self.map.contains_key(&id)
    }

    /// The type names of the resources present, for diagnostics.
    pub fn type_names(&self) -> Vec<&'static str> {
        let mut v: Vec<_> = self.map.values().map(|(_, n)| *n).collect();
        v.sort_unstable();
        v
    }
}

/// A resource a node type needs, declared at registration so validation can report it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ResourceRequirement {
    /// The resource's type id.
    pub id: TypeId,
    /// Its type name, for the diagnostic.
    pub name: &'static str,
}

impl ResourceRequirement {
    /// The requirement of a resource of type `T`.
    pub fn of<T: Any + Send>() -> Self {
        ResourceRequirement {
            id: TypeId::of::<T>(),
            name: type_name::<T>(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typed_access() {
        let mut r = Resources::new();
        r.insert(5u32);
        assert_eq!(r.get::<u32>(), Some(&5));
        *r.get_mut::<u32>().unwrap() += 1;
        assert_eq!(r.remove::<u32>(), Some(6));
        assert!(r.get::<u32>().is_none());
        assert_eq!(*r.get_or_default::<i8>(), 0);
    }
}
