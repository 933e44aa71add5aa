//! The names the scene's entities go by outside the simulator: an object the scenario calls
//! `cup#1` is the instance `cup#1` in predictions, blackboard entries (`{cup#1_pose}`), traces
//! and summaries; an unsuffixed `bottle` is `bottle#1` (the lowest number its class leaves
//! free); a human is named by the scenario's `id`.
//!
//! Inside the simulator the camera's track ids stay unique over every entity (objects `1…` in
//! the order added, humans [`crate::world::human_track_id`]), since the model's windows find
//! entities by track id alone; [`SceneNames`] translates them.

use crate::camera::class_of;
use crate::world::human_track_id;

/// The number of a name written `class#n` (`n` in its plain decimal form, `cup#01` is not).
pub fn written_number(name: &str) -> Option<u32> {
    let (_, n) = name.split_once('#')?;
    let number: u32 = n.parse().ok()?;
    (number.to_string() == n).then_some(number)
}

/// The instance (`class`, number) of each object, in the order of `names`: the number written
/// in the name, else the lowest number from 1 that no other object of its class has.
pub fn instance_numbers<S: AsRef<str>>(names: &[S]) -> Vec<(String, u32)> {
    let written: Vec<Option<u32>> = names.iter().map(|n| written_number(n.as_ref())).collect();
    let mut out: Vec<(String, u32)> = Vec::with_capacity(names.len());
    for (i, name) in names.iter().enumerate() {
        let class = class_of(name.as_ref()).to_owned();
        let number = written[i].unwrap_or_else(|| {
            let taken = |n: u32| {
                names
                    .iter()
                    .zip(&written)
                    .any(|(m, w)| *w == Some(n) && class_of(m.as_ref()) == class)
                    || out.iter().any(|(c, k)| *c == class && *k == n)
            };
            (1..).find(|n| !taken(*n)).unwrap_or(u32::MAX)
        });
        out.push((class, number));
    }
    out
}

/// The instance names (`cup#1`, `bottle#1`) of each object, in the order of `names`.
pub fn instance_names<S: AsRef<str>>(names: &[S]) -> Vec<String> {
    instance_numbers(names)
        .into_iter()
        .map(|(class, n)| format!("{class}#{n}"))
        .collect()
}

/// The translation from the simulator's track ids to the scene's names.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SceneNames {
    /// Per object in the order added (camera track `i + 1`): class and instance number.
    objects: Vec<(String, u32)>,
    /// The scenario's human ids.
    humans: Vec<u32>,
}

impl SceneNames {
    /// The names of a scene whose objects are named `object_names` (in the order added) and
    /// whose humans have the scenario ids `human_ids`.
    pub fn new<S: AsRef<str>>(object_names: &[S], human_ids: &[u32]) -> Self {
        SceneNames {
            objects: instance_numbers(object_names),
            humans: human_ids.to_vec(),
        }
    }

    /// The instance name of the object added `index`-th (from 0).
    pub fn instance(&self, index: usize) -> Option<String> {
        self.objects.get(index).map(|(c, n)| format!("{c}#{n}"))
    }

    /// Every object's instance name, in the order added.
    pub fn instances(&self) -> Vec<String> {
        (0..self.objects.len())
            .filter_map(|i| self.instance(i))
            .collect()
    }

    /// The instance number of the object with camera track id `track` (`index + 1`).
    pub fn object_number(&self, track: u32) -> Option<u32> {
        let index = usize::try_from(track.checked_sub(1)?).ok()?;
        self.objects.get(index).map(|(_, n)| *n)
    }

    /// The scenario id of the human with camera track id `track`.
    pub fn human_id(&self, track: u32) -> Option<u32> {
        self.humans
            .iter()
            .copied()
            .find(|id| human_track_id(*id) == track)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn written_numbers_are_kept_and_unsuffixed_names_take_the_lowest_free_one() {
        assert_eq!(
            instance_names(&["bottle", "cup#1", "cup#2"]),
            ["bottle#1", "cup#1", "cup#2"]
        );
        assert_eq!(
            instance_names(&["cup", "cup#1", "bottle#3", "bottle"]),
            ["cup#2", "cup#1", "bottle#3", "bottle#1"]
        );
        // Not a plain number: the name gets a free one.
        assert_eq!(instance_names(&["cup#01", "cup#1"]), ["cup#2", "cup#1"]);
        assert_eq!(written_number("cup#x"), None);
        assert_eq!(written_number("cup#7"), Some(7));
    }

    #[test]
    fn camera_tracks_translate_to_scene_names() {
        let names = SceneNames::new(&["bottle", "cup#1", "cup#2"], &[1, 7]);
        assert_eq!(names.object_number(1), Some(1));
        assert_eq!(names.object_number(2), Some(1));
        assert_eq!(names.object_number(3), Some(2));
        assert_eq!(names.object_number(0), None);
        assert_eq!(names.object_number(4), None);
        assert_eq!(names.human_id(human_track_id(7)), Some(7));
        assert_eq!(names.human_id(7), None);
        assert_eq!(names.instances(), ["bottle#1", "cup#1", "cup#2"]);
    }
}
