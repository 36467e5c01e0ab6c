"""The circle-criterion observer design from Python (PwlSystem.design_observer_circle, and
hysim.design("fe-beam")): certified without an SDP, re-checked here from the matrices it returns."""
import numpy as np
import pytest

import hysim


def rank_one_plant(n, seed, coupling=0.3):
    rng = np.random.default_rng(seed)
    S = rng.standard_normal((n, n)) / np.sqrt(n)
    A2 = S - (np.linalg.eigvals(S).real.max() + 0.5) * np.eye(n)
    d = rng.standard_normal(n)
    d *= coupling / np.linalg.norm(d)
    H = rng.standard_normal(n)
    H /= np.linalg.norm(H)
    C = rng.standard_normal((1, n))
    return hysim.PwlSystem(A=[A2 + np.outer(d, H), A2], B=np.zeros((n, 1)), C=C, H=H)


def largest_lmi_eigenvalues(m):
    """(4a) and (4b) rebuilt with numpy from the certificate's matrices, at 0.999 alpha."""
    A = [np.array(m["A1"]), np.array(m["A2"])]
    C, P = np.array(m["C"]), np.array(m["P"])
    H, L = np.array(m["H"]), np.array(m["L"]).reshape(-1, 1)
    lam, alpha = m["lambda"], m["alpha"]
    out = []
    for a, b in ((0, 1), (1, 0)):
        d = (A[a] - A[b]) @ H / (H @ H)
        Acl = A[b] - L @ C
        top = np.hstack([Acl.T @ P + P @ Acl + 0.999 * alpha * P, (P @ d + 0.5 * lam * H)[:, None]])
        M = np.vstack([top, np.append(P @ d + 0.5 * lam * H, -lam)[None, :]])
        out.append((np.linalg.eigvalsh(0.5 * (M + M.T)).max(), np.abs(M).max()))
    return out


def test_a_random_plant_is_certified_and_its_certificate_rechecks_in_numpy():
    plant = rank_one_plant(12, 4)
    d = plant.design_observer_circle()
    assert d["feasible"], d["message"]
    assert d["gains"]["L1"] == d["gains"]["L2"]
    bracket = d["alpha_bracket"]
    assert bracket["feasible"] <= bracket["infeasible"] <= 1.002 * bracket["feasible"]
    m = d["certificate_matrices"]
    assert m["V"] is None
    for top, scale in largest_lmi_eigenvalues(m):
        assert top <= 1e-9 * scale
    assert np.linalg.eigvalsh(np.array(m["P"])).min() > 0.0
    # The gain's exact rate, asked for again as a verification, is the same.
    v = plant.design_observer_circle(gain=d["gains"]["L1"])
    assert v["feasible"]
    assert v["certificate"]["alpha"] == pytest.approx(d["certificate"]["alpha"], rel=2e-3)


def test_no_common_lyapunov_matrix_is_reported_not_certified():
    A2 = np.array([[0.0, 1.0], [-1.0, -0.1]])
    plant = hysim.PwlSystem(A=[A2 + np.outer([0.0, 0.5], [1.0, 0.0]), A2], B=np.zeros((2, 1)), C=[[1.0, 0.0]], H=[1.0, 0.0])
    d = plant.design_observer_circle(gain=np.zeros((2, 1)))
    assert not d["feasible"]
    assert d["status"] == "infeasible"
    assert "circle criterion violated" in d["message"]


def test_fe_beam_from_python_matches_the_command(cli):
    code, printed = cli("design", "fe-beam", "--modes", "6")
    assert code == 0
    d = hysim.design("fe-beam", modes=6)
    for key in ("feasible", "status", "gains", "alpha_bracket", "states", "basis", "hamiltonian_tests"):
        assert d[key] == printed[key], key
    assert d["certificate"]["alpha"] == printed["certificate"]["alpha"]


@pytest.mark.parametrize(
    "call, error",
    [
        (lambda p: p.design_observer_circle(gain=np.zeros((3, 1))), hysim.ArgumentError),
        (lambda p: p.design_observer_circle(gain=np.full((12, 1), np.nan)), hysim.ArgumentError),
        (lambda p: p.design_observer_circle(gain_weight=-1.0), hysim.ArgumentError),
        (lambda p: hysim.design("fe-beam", modes=2.5), hysim.ArgumentError),
        (lambda p: hysim.design("fe-beam", modes=500), hysim.ArgumentError),
        (lambda p: hysim.design("fe-beam", mu=1.0), hysim.ArgumentError),
        (lambda p: hysim.design("beam", full=True), hysim.ArgumentError),
    ],
)
def test_bad_input_is_refused_by_name(call, error):
    with pytest.raises(error):
        call(rank_one_plant(12, 4))


def test_three_modes_are_refused_with_the_reason():
    A = np.diag([-1.0, -2.0])
    plant = hysim.PwlSystem(A=[A, A, A], B=np.zeros((2, 1)), C=[[1.0, 0.0]],
                            boundaries=[(0, 1, [1.0, 0.0]), (1, 2, [0.0, 1.0])])
    with pytest.raises(hysim.ModelError, match="bimodal"):
        plant.design_observer_circle()


def test_a_target_rate_gives_a_slower_certified_design():
    plant = rank_one_plant(12, 4)
    fastest = plant.design_observer_circle()
    slow = plant.design_observer_circle(target_alpha=0.5)
    assert slow["feasible"], slow["message"]
    assert 0.5 * (1 - 1e-3) <= slow["certificate"]["alpha"] < fastest["certificate"]["alpha"]
    with pytest.raises(hysim.ArgumentError):
        plant.design_observer_circle(target_alpha=-1.0)
