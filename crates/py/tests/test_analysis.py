"""cleft.analysis against REFERENCE.md ("Geometry" criteria and "Dimensional analysis")."""

import math
import os
from pathlib import Path

import numpy as np
import pytest

from cleft import analysis as an
from cleft.errors import InputError

DATA = Path(__file__).resolve().parents[3] / "data"
STUDY = DATA / "cf6_study.csv"


def rel(a, b):
    return abs(a - b) / abs(b)


# ---- closed-form criteria (REFERENCE.md "Geometry") ----------------------------------------


def test_reference_farley_cf_n280_alpha35_7():
    assert rel(an.farley_cf(280, 35.7, degrees=True), 34.965) < 1e-4
    assert rel(an.farley_cf(280, math.radians(35.7)), 34.965) < 1e-4


def test_reference_farley_sigma_f():
    assert rel(an.farley_sigma(0.344, 0.084887, 532032.0), 0.09229) < 1e-3


@pytest.mark.parametrize("alpha_deg, expected", [(98.1, 767.0), (55.0, 181.0), (1.8, 0.035)])
def test_reference_calladine_n200(alpha_deg, expected):
    assert rel(an.calladine(200, alpha_deg, degrees=True), expected) < 1e-2


def test_farley_cf_flat_facet_is_1000_cos0_limit():
    # alpha = theta (flat facet): CF = 1000 sin(pi/n)/sin(pi/n) * cos(0) = 1000 exactly.
    for n in (50, 200, 280):
        assert an.farley_cf(n, 2 * math.pi / n) == pytest.approx(1000.0, rel=1e-12)


def test_criteria_vectorise():
    cf = an.farley_cf(np.array([200, 280]), np.array([55.0, 35.7]), degrees=True)
    assert cf.shape == (2,)
    assert rel(cf[1], 34.965) < 1e-4


def test_cf5_is_cf_over_sigma_scales_with_b_c_and_ignores_dT_c():
    design = dict(n=280, alpha_deg=35.7, gamma_f=0.344, b_c=0.084887, volume=532032.0, dT_c=-40.0)
    c = an.criteria(design)
    assert rel(c["CF"], 34.965) < 1e-4
    assert rel(c["sigma_F"], 0.09229) < 1e-3
    assert c["CF5"] == pytest.approx(c["CF"] / c["sigma_F"], rel=1e-12)
    # CF5 in proportion to b_c (REFERENCE.md: the published CF5 column is not reproducible; test
    # the scaling only).
    for factor in (0.5, 2.0, 3.7):
        c2 = an.criteria({**design, "b_c": design["b_c"] * factor})
        assert c2["CF5"] / c["CF5"] == pytest.approx(factor, rel=1e-12)
    # ... and independent of the clefting-test temperature step.
    for dT in (-5.0, -80.0):
        assert an.criteria({**design, "dT_c": dT})["CF5"] == c["CF5"]
    assert an.farley_cf5(280, 35.7, 0.344, 2 * 0.084887, 532032.0, degrees=True) == pytest.approx(
        2 * c["CF5"], rel=1e-12
    )


def test_criteria_verdicts_and_missing_field():
    c = an.criteria(dict(n=200, alpha_deg=98.1))
    assert c["calladine_unstable"] and "CF5" not in c
    assert an.criteria(dict(n=200, alpha_deg=1.8))["calladine_unstable"] is False
    with pytest.raises(InputError, match="alpha_deg"):
        an.criteria(dict(n=200))


# ---- CF6 dimensional analysis (REFERENCE.md "Dimensional analysis") -------------------------

REF_EXPONENTS = [13.748, 13.697, 0.7295, 0.4175, -2.3170, -1.1718]
REF_ROUNDED = [13.75, 13.70, 0.729, 0.418, -2.317, -1.172]


@pytest.fixture(scope="module")
def study():
    return an.load_cf6_study(STUDY)


@pytest.fixture(scope="module")
def fit(study):
    return an.fit_cf6(study)


def test_load_cf6_study(study):
    assert len(study) == 13
    assert study.case[0] == "base" and study.varied_group[0] == 0
    assert list(study.varied_group[1:]) == [1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6]
    assert study.groups.shape == (13, 6)
    assert study.groups[0, 1] == 280 and study.cf6[0] == 0.103
    # The CSV note: row 4b's volumes give 0.0700 while the CF6 column (used by the fit) has 0.0796.
    i4b = study.case.index("4b")
    assert study.cf6_from_volumes[i4b] == pytest.approx(0.0700, abs=5e-5)
    assert study.cf6[i4b] == 0.0796
    assert study.clefted[1] is True and study.clefted[0] is False


def test_reference_cf6_exponents(fit):
    for got, ref in zip(fit.exponents, REF_EXPONENTS):
        assert rel(got, ref) < 2e-3


def test_reference_cf6_rounded_exponents(fit):
    np.testing.assert_array_equal(fit.exponents_rounded, REF_ROUNDED)


def test_reference_cf6_k_rounded_and_unrounded(fit):
    assert rel(fit.k_rounded, 4.876e-13) < 1e-3
    assert rel(fit.k, 4.929e-13) < 1e-3
    assert fit.k_for(REF_ROUNDED) == pytest.approx(fit.k_rounded, rel=1e-12)


def test_cf6_fitted_column_is_exact_at_base_and_follows_each_group(fit, study):
    assert fit.cf6_fitted[0] == pytest.approx(0.103, rel=1e-12)
    # Against the published law itself (REFERENCE.md exponents and k): the exponents are quoted
    # to a half-unit of their last digit (5e-4 for α1, α2; 5e-5 for the rest), so a row's ln CF6
    # can move by at most Σ|ln g_i|·δα_i ≈ 0.6 % at the base groups; use 1 %.
    ref_unrounded = 4.929e-13 * np.prod(study.groups ** np.array(REF_EXPONENTS), axis=1)
    np.testing.assert_allclose(fit.cf6_fitted, ref_unrounded, rtol=1e-2)
    ref_rounded = 4.876e-13 * np.prod(study.groups ** np.array(REF_ROUNDED), axis=1)
    np.testing.assert_allclose(fit.predict(study.groups, rounded=True), ref_rounded, rtol=1e-3)
    # The fitted column is the law evaluated at each row's own groups (row 3a has g1 = 0.00876).
    manual = fit.k * np.prod(study.groups**fit.exponents, axis=1)
    np.testing.assert_allclose(fit.cf6_fitted, manual, rtol=1e-12)


def test_fit_with_volume_column_differs_only_in_group4(study):
    # Investigation of the CSV note: fitting the CF6 recomputed from the volumes moves α4 (row 4b)
    # away from the reference, showing the published fit used the CF6 column.
    records = study.to_records()
    for r in records:
        r["CF6"] = (r["V_cleft"] / r["V_sym"] - 1) * 100
    f2 = an.fit_cf6(records)
    assert rel(f2.exponents[3], 0.4175) > 0.1
    for i in (0, 1, 2, 4, 5):
        assert rel(f2.exponents[i], REF_EXPONENTS[i]) < 2e-3


def test_fit_accepts_pandas_and_path(study):
    pd = pytest.importorskip("pandas")
    df = pd.DataFrame(study.to_records())
    df.loc[0, "varied_group"] = None
    np.testing.assert_allclose(an.fit_cf6(df).exponents, an.fit_cf6(STUDY).exponents, rtol=1e-12)


def test_reference_expanded_exponents(fit):
    ref = {
        "L_g": -10.704,
        "w_g": 13.75,
        "N": 13.70,
        "kappa_f": -1.172,
        "minus_dT_c": -1.172,
        "p_c": 1.147,
        "b_c": 2.317,
        "E_f_t_f": -0.729,
        "gamma_f": -2.735,
    }
    got = an.expand_exponents(fit, rounded=True)
    assert set(got) == set(ref)
    for k, v in ref.items():
        assert got[k] == pytest.approx(v, abs=1e-9), k
    unrounded = an.expand_exponents(fit)
    for k, v in ref.items():
        assert rel(unrounded[k], v) < 2e-3, k


def base_variables(fit):
    """Design variables that reproduce the base groups of the study (L_g from g5 with the
    Farley-reference film weight and buoyancy)."""
    g = fit.base_groups
    gamma_f, b_c = 0.344, 0.084887
    L_g = gamma_f / (g[4] * b_c)
    p_c = g[3] * gamma_f
    return dict(
        L_g=L_g,
        w_g=g[0] * L_g,
        N=g[1],
        E_f_t_f=p_c * L_g / g[2],
        p_c=p_c,
        gamma_f=gamma_f,
        b_c=b_c,
        kappa_f=1.75e-4,
        dT_c=-g[5] / 1.75e-4,
    )


def test_sensitivity_is_power_of_scale(fit):
    base = base_variables(fit)
    np.testing.assert_allclose(an.groups_from_variables(base), fit.base_groups, rtol=1e-12)
    rows = an.sensitivity(fit, base, rel=0.2, rounded=True)
    assert len(rows) == 9
    for r in rows:
        assert r.cf6_base == pytest.approx(0.103, rel=1e-12)
    by = {r.variable: r for r in rows}
    # REFERENCE expansion w_g^13.75: +20 % in w_g multiplies CF6 by 1.2^13.75.
    assert by["w_g"].cf6_plus / 0.103 == pytest.approx(1.2**13.75, rel=1e-12)
    assert by["L_g"].cf6_minus / 0.103 == pytest.approx(0.8**-10.704, rel=1e-12)
    assert by["gamma_f"].change_plus_pct == pytest.approx((1.2**-2.735 - 1) * 100, rel=1e-12)
    # Largest spread first: the gore width and the lobe count dominate.
    assert {rows[0].variable, rows[1].variable} == {"w_g", "N"}
    spreads = [abs(r.cf6_plus - r.cf6_minus) for r in rows]
    assert spreads == sorted(spreads, reverse=True)


def test_sensitivity_bad_input(fit):
    base = base_variables(fit)
    with pytest.raises(InputError, match="rel"):
        an.sensitivity(fit, base, rel=1.5)
    bad = dict(base)
    del bad["b_c"]
    with pytest.raises(InputError, match="b_c"):
        an.sensitivity(fit, bad)
    with pytest.raises(InputError, match="must be positive"):
        an.sensitivity(fit, {**base, "dT_c": 10.0})


def test_load_cf6_study_names_file_row_and_column(tmp_path):
    p = tmp_path / "bad.csv"
    text = STUDY.read_text().replace("1a,1,0.0106", "1a,1,zero")
    p.write_text(text)
    with pytest.raises(InputError) as e:
        an.load_cf6_study(p)
    msg = str(e.value)
    assert "bad.csv" in msg and "case 1a" in msg and "g1" in msg
    with pytest.raises(InputError, match="missing.csv"):
        an.load_cf6_study(tmp_path / "missing.csv")


def test_fit_needs_each_group_varied(study):
    records = [r for r in study.to_records() if r["varied_group"] != 3]
    with pytest.raises(InputError, match="g3"):
        an.fit_cf6(records)


def test_round_published():
    np.testing.assert_array_equal(
        an.round_published([13.748021, 13.696961, 0.729474, 0.417518, -2.317012, -1.171830]),
        REF_ROUNDED,
    )


def test_plot_sensitivity_tornado(fit, tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = an.sensitivity(fit, base_variables(fit), rel=0.2)
    fig = an.plot_sensitivity(rows)
    ax = fig.axes[0]
    assert ax.get_xscale() == "log"
    assert "CF6" in ax.get_xlabel()
    labels = [t.get_text() for t in ax.get_yticklabels()]
    assert len(labels) == 9 and "gore width" in labels[0]  # largest spread on top
    # Two bars per variable, spanning from the base CF6 to CF6 at −20 % and +20 %.
    bars = [p for p in ax.patches]
    assert len(bars) == 18
    top = rows[0]
    spans = sorted((b.get_x(), b.get_x() + b.get_width()) for b in bars[:2])
    assert spans[0][0] == pytest.approx(min(top.cf6_minus, top.cf6_plus))
    assert spans[1][1] == pytest.approx(max(top.cf6_minus, top.cf6_plus))
    # The base and critical lines.
    xs = sorted(ln.get_xdata()[0] for ln in ax.get_lines())
    assert xs == pytest.approx(sorted([0.103, 0.8]))
    fig.savefig(os.path.join(os.environ.get("CLEFT_PLOT_DIR", str(tmp_path)), "tornado.png"), dpi=80)
    plt.close(fig)
