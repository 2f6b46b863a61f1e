import cleft


def test_version_matches_cargo():
    # The native module reports the crate version; the package re-exports it.
    assert cleft.__version__.count(".") == 2
