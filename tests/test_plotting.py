"""Tests of ddg.plotting: the figure helpers every chapter uses."""

import json
import re

import numpy as np
import pytest

import ddg
from ddg import plotting


def _tetra():
    return ddg.tetrahedron()


def _spec(html):
    m = re.search(r'<script type="application/json" id="([^"]+)-spec">(.*?)</script>', html, re.S)
    assert m, "no JSON spec block"
    return m.group(1), json.loads(m.group(2).replace("<\\/", "</"))


def test_interactive_html_is_wrapped_and_offline():
    V, F = _tetra()
    html = plotting.interactive_mesh(V, F, title="t").to_html()
    assert html.startswith('<div class="ddg-interactive"')
    assert html.count('class="ddg-interactive"') == 1
    assert "<canvas" not in html  # the canvas is made in the browser
    # no CDN, no absolute URL to any host: the bundle path is relative to the site root
    assert not re.search(r"https?://", html.replace("http://www.w3.org", ""))
    assert "cdn" not in html.lower()
    assert plotting.PLOTLY_BUNDLE in html
    assert "data-content_root" in html
    view_id, spec = _spec(html)
    assert f'id="{view_id}"' in html
    assert spec["data"][0]["type"] == "mesh3d"


def test_repr_html_is_text_html_output():
    V, F = _tetra()
    view = plotting.interactive_mesh(V, F)
    assert view._repr_html_().startswith('<div class="ddg-interactive"')
    assert "4 faces" in repr(view)


def test_interactive_ids_are_unique():
    V, F = _tetra()
    a = plotting.interactive_mesh(V, F).to_html()
    b = plotting.interactive_mesh(V, F).to_html()
    assert _spec(a)[0] != _spec(b)[0]


def test_interactive_binary_compact_encoding():
    V, F = ddg.icosphere(3)  # 1280 faces
    html = plotting.interactive_mesh(V, F, scalars=V[:, 2]).to_html()
    _, spec = _spec(html)
    trace = spec["data"][0]
    assert trace["x"]["dtype"] == "f4" and "bdata" in trace["x"]
    assert trace["i"]["dtype"] == "u2"
    assert trace["intensitymode"] == "vertex"
    assert len(html) < 60_000


def test_interactive_face_scalars_and_wireframe():
    V, F = _tetra()
    html = plotting.interactive_mesh(V, F, scalars=np.arange(4.0) + 0.5, wireframe=True,
                                     flat_shading=False).to_html()
    _, spec = _spec(html)
    assert [t["type"] for t in spec["data"]] == ["mesh3d", "scatter3d"]
    # 4 faces and 4 vertices: per-vertex wins when ambiguous
    assert spec["data"][0]["intensitymode"] == "vertex"
    V, F = ddg.octahedron()
    _, spec = _spec(plotting.interactive_mesh(V, F, scalars=np.arange(len(F))).to_html())
    assert spec["data"][0]["intensitymode"] == "cell"


def test_interactive_page_budget_at_the_face_limit():
    V, F = ddg.icosphere(5)  # 20480 faces
    html = plotting.interactive_mesh(V, F, scalars=V[:, 0]).to_html()
    # well inside the 2 MB page budget; 60k faces stays under ~1.2 MB
    assert len(html) < 450_000


def test_interactive_rejects_large_meshes():
    V, F = ddg.icosphere(6)  # 81920 faces
    with pytest.raises(ValueError, match="decimate"):
        plotting.interactive_mesh(V, F)
    with pytest.raises(ValueError, match="at most 100"):
        plotting.interactive_mesh(*ddg.icosphere(2), max_faces=100)


def test_interactive_title_is_escaped():
    V, F = _tetra()
    html = plotting.interactive_mesh(V, F, title="</script><b>x</b>").to_html()
    assert "</script><b>" not in html


@pytest.mark.parametrize("bad", [
    (np.zeros((3, 4)), np.array([[0, 1, 2]])),
    (np.zeros((3, 3)), np.array([[0, 1, 3]])),
    (np.zeros((3, 3)), np.array([[0, 1]])),
    (np.full((3, 3), np.nan), np.array([[0, 1, 2]])),
])
def test_malformed_input_raises(bad):
    with pytest.raises(ValueError):
        plotting.interactive_mesh(*bad)


def test_scalars_of_wrong_length_raise():
    V, F = ddg.octahedron()
    with pytest.raises(ValueError, match="per vertex"):
        plotting.interactive_mesh(V, F, scalars=np.zeros(5))


def test_render_png_is_a_png_of_the_requested_size():
    from PIL import Image
    import io

    V, F = ddg.icosphere(1)
    png = plotting.render_png(V, F, scalars=V[:, 2], normals=ddg.vertex_normals(V, F),
                              window_size=(320, 200), title="test")
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    img = Image.open(io.BytesIO(png))
    assert img.size == (320, 200)
    assert len(img.convert("RGB").getcolors(maxcolors=1 << 16)) > 20  # not blank
    rgb = plotting.render_png(V, F, window_size=(320, 200), palette=False)
    assert Image.open(io.BytesIO(rgb)).mode == "RGB"


def test_show_mesh_returns_an_ipython_png():
    V, F = ddg.tetrahedron()
    img = plotting.show_mesh(V, F, scalars=np.arange(len(F)), window_size=(200, 150))
    assert img.format == "png"
    assert "image/png" in img._repr_mimebundle_()[0]


def test_plot_triangles_2d():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    V = np.array([[0, 0], [1, 0], [0.5, 0.8], [0.5, -0.8]])
    F = np.array([[0, 1, 2], [1, 0, 3]])
    ax = plotting.plot_triangles_2d(V, F, face_labels=True, highlight=[0], title="flap")
    assert len(ax.collections) == 1 and ax.get_title() == "flap"
    ax = plotting.plot_triangles_2d(V, F, scalars=[0.0, 1.0])
    assert ax.collections[0].get_array() is not None
    plt.close("all")


def test_import_ddg_stays_light():
    import subprocess
    import sys

    code = ("import sys, ddg, ddg.plotting; "
            "print(sorted(m for m in ('pyvista', 'plotly', 'matplotlib', 'vtk') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_interactive_view_with_caption_is_a_figure():
    V, F = ddg.icosphere(1)
    html = ddg.plotting.interactive_mesh(V, F, caption="An icosphere <level 1>").to_html()
    assert html.startswith('<figure class="ddg-interactive-figure">')
    assert "<figcaption>An icosphere &lt;level 1&gt;</figcaption></figure>" in html
    assert "<figure" not in ddg.plotting.interactive_mesh(V, F).to_html()


@pytest.mark.parametrize("window_size, title", [((420, 380), "error (deg)"),
                                                ((560, 420), "kappa_min (mirrored)"),
                                                ((800, 500), None)])
def test_colour_bar_labels_and_title_stay_inside_the_image(window_size, title):
    import io as _io

    from PIL import Image

    V, F = ddg.icosphere(2)
    png = plotting.render_png(V, F, scalars=1000 * V[:, 2] - 2.0, window_size=window_size,
                              scalar_bar_title=title, palette=False)
    img = np.asarray(Image.open(_io.BytesIO(png)).convert("L"))
    assert img.shape == (window_size[1], window_size[0])
    # a clipped label or title leaves dark pixels in the outermost columns and rows
    assert img[:, -4:].min() > 200 and img[:4, :].min() > 200 and img[-4:, :].min() > 200
    # ... and the bar is there: dark label text in the right quarter of the image
    assert img[:, 3 * window_size[0] // 4:].min() < 80


def test_interactive_sequence_has_a_slider_over_every_shape():
    V, F = ddg.icosphere(2)
    shapes = np.stack([V * (1 + 0.1 * k) for k in range(4)])
    view = plotting.interactive_mesh_sequence(shapes, F, scalars=shapes[:, :, 2],
                                              labels=["a", "b", "c", "d"], caption="grow")
    html = view.to_html()
    assert 'class="ddg-interactive-figure"' in html and "<figcaption>grow</figcaption>" in html
    _, spec = _spec(html)
    (slider,) = spec["layout"]["sliders"]
    assert [st["label"] for st in slider["steps"]] == ["a", "b", "c", "d"]
    last = slider["steps"][3]["args"][0]
    np.testing.assert_allclose(last["x"][0], shapes[3, :, 0], rtol=1e-6, atol=1e-7)
    np.testing.assert_allclose(last["intensity"][0], shapes[3, :, 2], rtol=1e-6, atol=1e-7)
    trace = spec["data"][0]
    assert trace["cmin"] == pytest.approx(shapes[:, :, 2].min())
    assert trace["cmax"] == pytest.approx(shapes[:, :, 2].max())
    # one box for the whole sequence: the largest shape fits
    scene = spec["layout"]["scene"]
    assert scene["xaxis"]["range"][1] >= shapes[3, :, 0].max()
    assert not re.search(r"https?://", html.replace("http://www.w3.org", ""))


@pytest.mark.parametrize("kwargs, match", [
    (dict(shapes=np.zeros((2, 4))), "shape"),
    (dict(labels=["only one"]), "labels"),
    (dict(scalars=np.zeros((3, 4))), "scalars"),
    (dict(scalars=np.full((2, 4), np.nan)), "non-finite"),
])
def test_interactive_sequence_errors(kwargs, match):
    V, F = _tetra()
    args = dict(shapes=np.stack([V, 2 * V]))
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        plotting.interactive_mesh_sequence(args.pop("shapes"), F, **args)
