"""ONNX out and in (`pinpoint export --onnx`, `pinpoint import --onnx`, docs/python.md):
the exported graph passes onnx's checker; evaluated (onnx's ReferenceEvaluator when the
installed onnx has it, and a numpy evaluation of its nodes) it gives the flight module's
commands; the same CNN-GRU built in PyTorch, exported by torch.onnx.export and imported,
flies as PyTorch computes it. Skipped with the reason when onnx or torch is absent."""
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import pinpoint

onnx = pytest.importorskip("onnx", reason="python3-onnx is not installed (apt-get install python3-onnx)")
from onnx import numpy_helper  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
TINY = str(ROOT / "tests" / "data" / "train_tiny.toml")
sys.path.insert(0, str(ROOT / "examples" / "python"))
INFERRED = 1 << 16  # the executive's status bit: the network ran (docs/icd.md)
TOLERANCE = 1e-5    # |thrust - reference| / Tmax (float32 in another order; pinpoint export checks 1e-5)


def run(pinpoint_bin, *args):
    r = subprocess.run([pinpoint_bin, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr + r.stdout
    return r.stdout


@pytest.fixture(scope="module")
def exported(out_dir, pinpoint_bin):
    """A 1-update tiny image run (the context inputs on), its graph and its blob."""
    d = out_dir / "onnx"
    d.mkdir(exist_ok=True)
    config = d / "train_context.toml"
    config.write_text(pathlib.Path(TINY).read_text() + "context_inputs = true\n")
    run(pinpoint_bin, "train", "--mode", "image", "--config", config, "--out", d / "run", "--updates", 1,
        "--threads", 1, "--overwrite")
    run(pinpoint_bin, "export", "--checkpoint", d / "run" / "checkpoint.bin", "--onnx", d / "policy.onnx",
        "--blob", d / "policy.blob", "--episodes", 1)
    return d


def fly_and_compare(blob, step, frame_norm, episodes=2, seed=5):
    """Flies `blob` through FlightModule; at every step where the network ran, the same
    inputs go to step(frame, vector, h) -> (action, h_next), whose command (the
    executive's clamp) must match. Returns the worst error / Tmax and the steps compared."""
    env = pinpoint.Env(config=TINY, seed=seed)
    fm = pinpoint.FlightModule(weights=str(blob), config=TINY)
    tmax = env.action_space["high"]
    from flight_io import AccelResidual, action_to_thrust, standardise, vector_input
    worst, compared = 0.0, 0
    accel = AccelResidual(tmax_n=tmax)  # TINY flies the embedded vehicle
    for _ in range(episodes):
        obs, info = env.reset()
        fm.reset(info["scenario"])
        accel.reset()
        h, prev = np.zeros((1, 73), np.float32), np.zeros(3)
        while True:
            residual = accel.step(prev, obs["altimeter"][1], valid=True)
            thrust, status = fm.step(obs)
            if status & INFERRED:
                frame = standardise(obs["frame"]) if frame_norm == "standardise" else obs["frame"]
                vec = vector_input(obs["altimeter"], prev, obs["sun_dir"], tmax, residual)
                action, h = step(frame.reshape(1, 1, 16, 16), vec.reshape(1, -1), h)
                worst = max(worst, float(np.max(np.abs(thrust - action_to_thrust(action.reshape(3), tmax)))) / tmax)
                compared += 1
            prev = thrust
            obs, _, terminated, truncated, info = env.step(thrust)
            if terminated or truncated:
                break
    return worst, compared


# ---- a numpy evaluation of the graph's nodes (ONNX semantics of each op) -------------

def _conv(x, w, b, strides, pads):
    xp = np.pad(x, ((0, 0), (0, 0), (pads[0], pads[2]), (pads[1], pads[3])))
    n, _, hp, wp = xp.shape
    oh, ow = (hp - 3) // strides[0] + 1, (wp - 3) // strides[1] + 1
    out = np.zeros((n, w.shape[0], oh, ow), np.float32) + b.reshape(1, -1, 1, 1)
    for ky in range(3):
        for kx in range(3):
            patch = xp[:, :, ky:ky + strides[0] * (oh - 1) + 1:strides[0], kx:kx + strides[1] * (ow - 1) + 1:strides[1]]
            out += np.einsum("oc,nchw->nohw", w[:, :, ky, kx], patch)
    return out


def _gru(node, x, W, R, B, h):
    H = node["hidden_size"]
    assert node.get("linear_before_reset", 0) == 1
    sig = lambda v: 1.0 / (1.0 + np.exp(-v))  # noqa: E731
    g, r_ = x[0] @ W[0].T + B[0, :3 * H], h[0] @ R[0].T + B[0, 3 * H:]
    z = sig(g[:, :H] + r_[:, :H])
    r = sig(g[:, H:2 * H] + r_[:, H:2 * H])
    n = np.tanh(g[:, 2 * H:] + r * r_[:, 2 * H:])
    h1 = ((1 - z) * n + z * h[0]).astype(np.float32)
    return h1[None, None], h1[None]


def evaluate_numpy(model, feeds):
    env = {t.name: numpy_helper.to_array(t) for t in model.graph.initializer}
    env.update(feeds)
    for node in model.graph.node:
        a = {x.name: onnx.helper.get_attribute_value(x) for x in node.attribute}
        i = [env[n] if n else None for n in node.input]
        op = node.op_type
        if op in ("Sub", "Mul"):
            out = [i[0] - i[1] if op == "Sub" else i[0] * i[1]]
        elif op == "Conv":
            out = [_conv(i[0], i[1], i[2], a.get("strides", [1, 1]), a["pads"])]
        elif op == "Tanh":
            out = [np.tanh(i[0])]
        elif op == "Reshape":
            out = [i[0].reshape(i[1])]
        elif op == "Gemm":
            assert a.get("transB") == 1 and not a.get("transA")
            out = [i[0] @ i[1].T + i[2]]
        elif op == "Concat":
            out = [np.concatenate(i, axis=a["axis"])]
        elif op == "Slice":
            sl = [slice(None)] * i[0].ndim
            for s, e, ax in zip(i[1], i[2], i[3]):
                sl[ax] = slice(s, e)
            out = [i[0][tuple(sl)]]
        elif op == "GRU":
            out = list(_gru(a, i[0], i[1], i[2], i[3], i[5]))
        else:
            raise AssertionError(f"op {op} not evaluated here")
        for name, value in zip(node.output, out):
            env[name] = value.astype(np.float32)
    return [env[o.name] for o in model.graph.output]


# ---- the tests -----------------------------------------------------------------------

def test_export_passes_the_checker(exported):
    model = onnx.load(str(exported / "policy.onnx"))
    onnx.checker.check_model(model, full_check=True)
    inferred = onnx.shape_inference.infer_shapes(model, strict_mode=True)
    shapes = {v.name: [d.dim_value for d in v.type.tensor_type.shape.dim] for v in inferred.graph.output}
    assert shapes == {"action": [1, 3], "h_next": [1, 73]}
    assert [(o.domain, o.version) for o in model.opset_import] == [("", 13)]
    meta = {p.key: p.value for p in model.metadata_props}
    assert meta["pinpoint.frame_norm"] == "none"


def test_graph_evaluated_by_numpy_flies_like_the_flight_module(exported):
    model = onnx.load(str(exported / "policy.onnx"))

    def step(frame, vec, h):
        return evaluate_numpy(model, {"frame": frame, "vector": vec, "h": h})

    worst, compared = fly_and_compare(exported / "policy.blob", step, "none")
    assert compared > 10
    assert worst <= TOLERANCE, worst


def test_graph_evaluated_by_onnx_reference_flies_like_the_flight_module(exported):
    reference = pytest.importorskip(
        "onnx.reference", reason=f"onnx {onnx.__version__} has no onnx.reference.ReferenceEvaluator (onnx >= 1.13)")
    session = reference.ReferenceEvaluator(str(exported / "policy.onnx"))

    def step(frame, vec, h):
        return session.run(None, {"frame": frame, "vector": vec, "h": h})

    worst, compared = fly_and_compare(exported / "policy.blob", step, "none")
    assert compared > 10
    assert worst <= TOLERANCE, worst


@pytest.mark.parametrize("context,terminal", [(True, True), (True, False), (False, False)])
def test_pytorch_export_imported_flies_like_pytorch(out_dir, pinpoint_bin, context, terminal):
    torch = pytest.importorskip("torch", reason="python3-torch is not installed (apt-get install python3-torch)")
    from onnx_policy import TERMINAL, FlightNet, export_onnx
    torch.manual_seed(11)  # the twin's initial weights: PyTorch's default initialisation, seeded
    model = FlightNet(context=context, terminal=terminal)
    with torch.no_grad():
        model.norm.image_offset.fill_(0.05)
        model.norm.image_scale.fill_(0.9)
        model.norm.vector_offset[:2] = torch.tensor([2000.0, -25.0])
        model.norm.vector_scale[:2] = torch.tensor([1e-3, 0.05])
        if terminal:
            model.norm.vector_offset[TERMINAL] = 1000.0
            model.norm.vector_scale[TERMINAL] = 0.02
    d = out_dir / f"onnx_torch_{int(context)}{int(terminal)}"
    d.mkdir(exist_ok=True)
    export_onnx(model, d / "torch.onnx")
    onnx.checker.check_model(onnx.load(str(d / "torch.onnx")), full_check=True)
    run(pinpoint_bin, "import", "--onnx", d / "torch.onnx", "--frame-norm", "standardise", "--config", TINY,
        "--out", d / "imported.bin", "--overwrite")
    run(pinpoint_bin, "export", "--checkpoint", d / "imported.bin", "--out", d / "imported.hpp",
        "--blob", d / "imported.blob", "--episodes", 1)
    assert "namespace pinpoint::flight::generated::imported" in (d / "imported.hpp").read_text()

    def step(frame, vec, h):
        with torch.no_grad():
            a, h1 = model(torch.from_numpy(frame), torch.from_numpy(vec), torch.from_numpy(h))
        return a.numpy(), h1.numpy()

    worst, compared = fly_and_compare(d / "imported.blob", step, "standardise")
    assert compared > 10
    assert worst <= TOLERANCE, worst
