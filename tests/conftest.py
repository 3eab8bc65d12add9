"""Test-suite settings shared by every test module."""

from hypothesis import settings

# Property tests are seeded (the same examples on every run and on CI) and carry no per-example
# deadline: a busy 2-core machine must not turn a slow example into a failure.
settings.register_profile("pipescan", derandomize=True, deadline=None)
settings.load_profile("pipescan")


# --------------------------------------------------------------------------------------------
# a small synthetic block of samples, to test each check and writer alone
# --------------------------------------------------------------------------------------------
import numpy as np  # noqa: E402
import pytest  # noqa: E402


def _synthetic_block(
    n: int = 20,
    *,
    start: int = 0,
    sample_time: float = 0.01,
    segments: tuple[int, ...] | None = None,
    kinds: tuple[str, ...] | None = None,
    seed: int = 0,
    **fields,
):
    """A SampleBlock of ``n`` samples with smooth made-up values; any field may be given.

    ``segments`` gives the segment of each sample (default: two segments, halves); ``kinds`` the
    kind word of each segment (default ``approach`` then ``sweep``).
    """
    from pipescan.geometry.welds import Side
    from pipescan.planning.samples import KIND_CODES, SIDE_CODES, SampleBlock
    from pipescan.planning.segments import SegmentKind

    rng = np.random.default_rng(seed)
    k = np.arange(start, start + n)
    seg = np.asarray(segments if segments is not None else (k - start) * 2 // max(n, 1),
                     dtype=np.int64)  # fmt: skip
    words = kinds if kinds is not None else ("approach", "sweep")
    codes = np.array([KIND_CODES.index(SegmentKind(w)) for w in words], dtype=np.int64)
    t = k * sample_time
    base = {
        "t": t.astype(float),
        "segment": seg,
        "kind": codes[seg],
        "side": np.full(n, SIDE_CODES.index(Side.RUN), dtype=np.int64),
        "s": np.abs(np.sin(t)),
        "x": np.column_stack([0.4 + 0.01 * np.cos(t), 0.02 + 0.01 * np.sin(t), -0.3 + 0 * t,
                              np.pi + 0.1 * np.sin(t)]),
        "dx": 0.01 * rng.standard_normal((n, 4)),
        "ddx": 0.01 * rng.standard_normal((n, 4)),
        "q": np.column_stack([0.1 * np.sin(t), np.pi - 0.2 + 0 * t, 0.3 + 0.01 * np.cos(t),
                              0.2 + 0 * t]),
        "dq": 0.1 * np.column_stack([np.cos(t), 0 * t, -0.1 * np.sin(t), 0 * t]),
        "ddq": 0.1 * np.column_stack([-np.sin(t), 0 * t, -0.1 * np.cos(t), 0 * t]),
        "u": np.where(codes[seg] == KIND_CODES.index(SegmentKind.APPROACH), np.nan, t),
        "v": np.where(codes[seg] == KIND_CODES.index(SegmentKind.APPROACH), np.nan, 0.5 * t),
        "tilt": np.where(codes[seg] == KIND_CODES.index(SegmentKind.APPROACH), np.nan,
                         np.radians(5.0) + 0 * t),
    }  # fmt: skip
    base.update({name: np.asarray(value) for name, value in fields.items()})
    return SampleBlock(start, **base)


@pytest.fixture
def make_block():
    """Factory of small synthetic :class:`~pipescan.planning.samples.SampleBlock` objects."""
    return _synthetic_block


def split_block(block, sizes):
    """The block cut into consecutive blocks of the given sizes (the rest in the last)."""
    from pipescan.planning.samples import SAMPLE_FIELDS, SampleBlock

    out, a = [], 0
    for size in [*sizes, len(block)]:
        b = min(len(block), a + size)
        if b > a:
            part = {f: getattr(block, f)[a:b] for f in SAMPLE_FIELDS}
            out.append(SampleBlock(block.start + a, **part))
        a = b
    return out


@pytest.fixture
def split():
    """``split(block, sizes)``: a block cut into consecutive blocks."""
    return split_block


# --------------------------------------------------------------------------------------------
# a small planned scan and its plan page (two sides of a short girth-weld arc), for the page
# --------------------------------------------------------------------------------------------
SMALL_PLAN_SPAN = 0.6  # rad of the girth weld scanned: 16 sweeps a side, a plan in ~2 s


def small_config_text(span: float = SMALL_PLAN_SPAN, pattern: str = "meander") -> str:
    """A working circumferential config (both sides) scanning ``span`` rad of the weld."""
    import re

    from pipescan.io.config import example_config

    text = example_config("circumferential", pattern)
    return re.sub(r"(?m)^span = .*$", f"span = {span!r}", text)


@pytest.fixture(scope="session")
def small_plan_page(tmp_path_factory):
    """``(plan, path)``: the small plan and its ``plan.html``."""
    from pipescan.io.config import config_from_text
    from pipescan.planning.planner import plan_scan
    from pipescan.plotting.page import write_plan_page

    plan = plan_scan(config_from_text(small_config_text(), source="small.toml"))
    path = write_plan_page(plan, tmp_path_factory.mktemp("page") / "plan.html")
    return plan, path
