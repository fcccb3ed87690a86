//! Face and vertex normals.
//!
//! - [`newell`]: a polygon's unit normal by Newell's method (exact for planar polygons,
//!   a least-squares-like best plane for non-planar ones).
//! - [`accumulate`]: the lecture's average unit normal `N_v = ΣN_k / |ΣN_k|` of the
//!   polygons sharing each vertex, optionally weighted by polygon area.

use glam::Vec3;

/// Newell's vector of a polygon, `2 · area · unit normal` for a planar polygon:
/// `N_x = Σ (y_i − y_j)(z_i + z_j)`, `N_y = Σ (z_i − z_j)(x_i + x_j)`,
/// `N_z = Σ (x_i − x_j)(y_i + y_j)`, `j = i + 1 mod n`.
///
/// The sum is translation-invariant, so it is taken relative to the first corner: far
/// from the origin this keeps the f32 products small and the result accurate.
pub fn newell_vector(points: impl Iterator<Item = Vec3> + Clone) -> Vec3 {
    let Some(origin) = points.clone().next() else {
        return Vec3::ZERO;
    };
    let next = points.clone().cycle().skip(1);
    points
        .zip(next)
        .map(|(a, b)| {
            let (a, b) = (a - origin, b - origin);
            Vec3::new(
                (a.y - b.y) * (a.z + b.z),
                (a.z - b.z) * (a.x + b.x),
                (a.x - b.x) * (a.y + b.y),
            )
        })
        .sum()
}

/// Newell's normal of a (possibly non-planar) polygon, normalised (zero if degenerate):
/// `N_x = Σ (y_i − y_j)(z_i + z_j)`, `N_y = Σ (z_i − z_j)(x_i + x_j)`,
/// `N_z = Σ (x_i − x_j)(y_i + y_j)`, `j = i + 1 mod n`.
pub fn newell(points: impl Iterator<Item = Vec3> + Clone) -> Vec3 {
    newell_vector(points).normalize_or_zero()
}

/// The centroid (mean of the corners) of a polygon.
pub fn centroid(points: impl Iterator<Item = Vec3>) -> Vec3 {
    let (sum, n) = points.fold((Vec3::ZERO, 0u32), |(s, n), p| (s + p, n + 1));
    if n == 0 {
        Vec3::ZERO
    } else {
        sum / n as f32
    }
}

/// Averaged vertex normals `N_v = ΣN_k / |ΣN_k|`.
///
/// `polygons` yields, per polygon, its corner slice and the vector it contributes to each
/// of its corners (its unit normal for the lecture's average, or its unit normal times its
/// area for the area-weighted average). `key[v]` is the accumulation slot of vertex `v`
/// (itself, or the first vertex at the same position when welding). A vertex whose sum
/// (nearly) cancels, `|ΣN_k| ≤ 10⁻⁴ Σ|N_k|` (a triangle and its reversed duplicate), has
/// no average and gets `None`: no single normal there faces every polygon around it, so
/// the mesh gives each polygon its own ([`super::Mesh::from_polygons`]); a vertex no
/// polygon uses gets `+Y`.
pub fn accumulate<'a>(
    vertex_count: usize,
    key: &[u32],
    polygons: impl Iterator<Item = (&'a [u32], Vec3)>,
) -> Vec<Option<Vec3>> {
    // Per slot: ΣN_k, Σ|N_k| and whether any polygon uses it.
    let mut acc = vec![(Vec3::ZERO, 0.0f32, false); vertex_count];
    for (corners, contribution) in polygons {
        let weight = contribution.length();
        for &v in corners {
            let slot = &mut acc[key[v as usize] as usize];
            slot.0 += contribution;
            slot.1 += weight;
            slot.2 = true;
        }
    }
    (0..vertex_count)
        .map(|v| {
            let (sum, total, used) = acc[key[v] as usize];
            if !used {
                Some(Vec3::Y)
            } else if sum.length() <= 1e-4 * total {
                None
            } else {
                Some(sum.normalize())
            }
        })
        .collect()
}
