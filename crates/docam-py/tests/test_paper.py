"""The paper's numerical examples in Python, as the Rust tests check them: Fig. 12 (App. A),
Sec. 6.3 (Eq. 117–119) and App. B.3 (Eq. 155–157)."""

import numpy as np

import docam
from docam import article, hom


def unit_frobenius_positive_g33(g):
    g = g / np.linalg.norm(g)
    return -g if g[2, 2] < 0 else g


def test_fig12_dlt_of_eq129_gives_eq130():
    # The DLT of App. A (Eq. 124–127) on the page corners ρ_k and their images μ_k (Eq. 129).
    for method in ("dlt", "normalized"):
        g, mask = docam.find_homography(
            article.FIG12_PAGE_CORNERS, article.FIG12_IMAGE_CORNERS, method
        )
        assert g[2, 2] == 1.0 and mask.ravel().tolist() == [1, 1, 1, 1]
        # Eq. 130 is printed with four decimals, at unit Frobenius norm with g33 > 0.
        g = unit_frobenius_positive_g33(g)
        assert np.abs(g - article.FIG12_HOMOGRAPHY).max() < 1e-4, g


def test_fig12_corners_map_through_g_and_back():
    g, _ = docam.find_homography(article.FIG12_PAGE_CORNERS, article.FIG12_IMAGE_CORNERS)
    # μ = P_G[ρ] (Eq. 85) and ρ = P_{G⁻¹}[μ] (Eq. 89), on the batch of four corners.
    mu = hom.P(g, article.FIG12_PAGE_CORNERS)
    assert np.abs(mu - article.FIG12_IMAGE_CORNERS).max() < 1e-9
    rho = hom.P_s_inv(g, article.FIG12_IMAGE_CORNERS, 1.0)
    assert np.abs(rho - article.FIG12_PAGE_CORNERS).max() < 1e-9


def test_sec63_reference_plane_of_eq117_is_eq118():
    phi, theta, gamma = article.SEC63_EULER
    q = docam.rotation_zyz(phi, theta, gamma)  # Eq. 107
    pi = hom.reference_plane(q, article.SEC63_TRANSLATION)  # Π = [q1 q2 s], Eq. 84
    assert np.abs(pi - article.SEC63_PLANE).max() <= 1e-4, pi


def test_sec63_homography_of_the_centred_camera_is_k_times_pi():
    # Eq. 86 with R = I, t = 0: G = K Π; its third row is Π's (K's is [0 0 1]), as in Eq. 119.
    q = docam.rotation_zyz(*article.SEC63_EULER)
    g = article.APPB_K @ hom.reference_plane(q, article.SEC63_TRANSLATION)
    assert np.abs(g[2] - article.SEC63_HOMOGRAPHY[2]).max() <= 1e-4
    # The horizon of the plane, m_∞ = Π⁻ᵀ l_∞, is parallel to its normal q_3 (Eq. 67).
    pi = hom.reference_plane(q, article.SEC63_TRANSLATION)
    assert np.allclose(np.cross(hom.horizon(pi), q[:, 2]), 0.0, atol=1e-12)


def test_appb_eq147_on_eq155_gives_eq156_and_f_of_eq148():
    k = docam.intrinsics_from_w(article.APPB_W)
    # Eq. 155 has four decimals (w12 = 0.0005 known to 10 %): K to 1.5e-3, except that the sign
    # normalization of W̃ (CONVENTIONS.md, pitfalls) flips k12 against the printed Eq. 156.
    assert abs(k[0, 1] + article.APPB_K[0, 1]) < 1.5e-3 and k[0, 1] > 0
    entries = [(0, 0), (0, 2), (1, 1), (1, 2), (2, 2)]
    assert max(abs(k[i] - article.APPB_K[i]) for i in entries) < 1.5e-3, k
    # Eq. 148 with s_x = s_y = 752/2 · 6e-3 mm (Eq. 157) and σ = 0: about 6.00 mm.
    s = 752 / 2 * 6e-3
    f = docam.focal_from_k(k, s, s)
    assert abs(f - 6.0054) < 1e-4 and abs(f - article.APPB_FOCAL_MM) < 3e-3


def test_appb_closed_form_recovers_k_from_exact_homographies():
    k = np.array([[812.0, 1.3, 318.0], [0.0, 797.0, 251.0], [0.0, 0.0, 1.0]])
    homographies = []
    for angles in [(0.4, 0.1, 0.0), (-0.3, 0.35, 0.5), (0.1, -0.45, -0.3), (0.5, 0.4, 1.0)]:
        r = docam.rotation_zyz(*angles)
        t = np.array([0.1, -0.2, 5.0])
        homographies.append(k @ np.column_stack([r[:, 0], r[:, 1], t]))  # Eq. 132
    assert np.allclose(docam.closed_form(homographies), k, rtol=1e-9, atol=1e-7)


def test_table1_operators_on_one_point_and_a_batch():
    x = np.array([[1.0, 2.0], [3.0, -4.0]])
    assert np.array_equal(hom.H(x), [[1, 2, 1], [3, -4, 1]])
    assert np.array_equal(hom.H_s(x[0], 3.0), [1, 2, 3])
    assert np.array_equal(hom.H_0(x[1]), [3, -4, 0])
    y = hom.H_s(x, 2.0)
    assert np.array_equal(hom.S(y), [2.0, 2.0])
    assert np.array_equal(hom.H_0_inv(y), x)
    assert np.allclose(hom.H_inv(y), x / 2.0)  # H⁻¹[H_s[x]] = x / s
    assert np.allclose(hom.H_s_inv(y, 2.0), x)  # H_s⁻¹ H_s = identity
    # H_s[x] = Ξ_s H[x] (Eq. 12)
    assert np.allclose(hom.H_s(x, 5.0), (hom.Xi(5.0) @ hom.H(x).T).T)
    # an ideal point has no H⁻¹: NaN
    assert np.isnan(hom.H_inv([1.0, 2.0, 0.0])).all()
    assert hom.is_ideal([1.0, 2.0, 0.0]) and not hom.is_ideal([1.0, 2.0, 1.0])
    # P_{M,s} = P_{Ξ_s⁻¹ M Ξ_s} (Eq. 18), and λM is the same projection as M (Eq. 16)
    m = np.array([[2.0, 0.0, 1.0], [0.0, 2.0, 0.0], [0.1, 0.0, 1.0]])
    xi = hom.Xi(2.0)
    assert np.allclose(hom.P_s(m, x, 2.0), hom.P(np.linalg.inv(xi) @ m @ xi, x))
    assert np.allclose(hom.P(-3.0 * m, x), hom.P(m, x))
    # points of dimension 1 and 3
    assert np.array_equal(hom.H([[5.0], [6.0]]), [[5, 1], [6, 1]])
    assert hom.Xi(7.0, 3).shape == (4, 4)


def test_lines_of_the_plane():
    l1 = hom.line_through([0.0, 1.0], [1.0, 1.0])  # y = 1
    assert np.array_equal(l1, [0, 1, -1])
    l2 = hom.line_through([[2.0, 0.0]], [[2.0, 5.0]])  # x = 2, as a batch of one
    assert np.allclose(hom.intersection(l1, l2), [[2.0, 1.0]])
    parallel = hom.parallel_line(l1, 3.0)
    assert hom.are_parallel(l1, parallel)
    assert np.isnan(hom.intersection(l1, parallel)).all()
    assert hom.is_ideal(hom.meet(l1, parallel))
    assert np.allclose(np.cross(hom.ideal_point(l1), np.cross(l1, hom.LINE_AT_INFINITY)), 0.0)
    assert np.allclose(hom.line_direction(l1), [-1.0, 0.0])
    # m = Π⁻ᵀ l (Eq. 59): the image of a line holds the images of its points.
    pi = np.array([[1.0, 0.2, 3.0], [0.1, 1.0, -1.0], [0.01, 0.02, 1.0]])
    m = hom.transform_line(pi, l1)
    images = hom.P(pi, np.array([[0.0, 1.0], [4.0, 1.0]]))
    assert np.allclose(hom.H(images) @ m, 0.0, atol=1e-12)
