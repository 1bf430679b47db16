"""The flight network (CNN-GRU) in PyTorch, under the names `pinpoint import --onnx`
reads (docs/python.md, "ONNX"), and the few conversions a PyTorch policy needs to see
what the flight module sees: the frame normalisation, the vector input, the executive's
command from the action.

    model = FlightNet(context=True)          # conv1..conv4, vec, gru, fc1..fc3, norm.*
    export_onnx(model, "policy.onnx")         # one step: frame, vector, h -> action, h_next
    pinpoint import --onnx policy.onnx --frame-norm standardise --out policy.bin
"""
import numpy as np
import torch
from torch import nn

from flight_io import AccelResidual, action_to_thrust, standardise, vector_input  # noqa: F401 (re-exported)

IMAGE = 16      # camera.size of the flight network
HIDDEN = 73     # GRU state
VECTOR = 10     # altitude, vertical velocity, previous command / Tmax (3), sun direction (3),
                # the acceleration residual (flight_io.AccelResidual), the altitude again
TERMINAL = 9    # its index: the terminal altitude u = tanh((alt - offset) * scale)


class Norm(nn.Module):
    """The input normalisation u = (x - offset) * scale of the flight module (buffers:
    the initializers norm.image_offset, norm.image_scale, norm.vector_offset,
    norm.vector_scale; the context entries of the vector keep offset 0 and scale 1; the
    terminal altitude's are its centre [m] and 1 / its range [1/m])."""

    def __init__(self):
        super().__init__()
        self.register_buffer("image_offset", torch.tensor(0.0))
        self.register_buffer("image_scale", torch.tensor(1.0))
        self.register_buffer("vector_offset", torch.zeros(VECTOR))
        self.register_buffer("vector_scale", torch.ones(VECTOR))


class FlightNet(nn.Module):
    """conv1..conv4 (3x3, padding 1, strides 1, 2, 1, 2, tanh) -> 128; vec (2, 8, 9 or 10
    -> 16, tanh: the altimeter, then the context without or with the residual, then the
    terminal altitude); GRU 144 -> 73; fc1 30 tanh, fc2 30 tanh, fc3 3 linear: the action."""

    def __init__(self, context=True, residual=True, terminal=False):
        super().__init__()
        self.context = context
        self.width = ((VECTOR if terminal else TERMINAL) if residual else 8) if context else 2
        self.norm = Norm()
        self.conv1 = nn.Conv2d(1, 4, 3, 1, 1)
        self.conv2 = nn.Conv2d(4, 4, 3, 2, 1)
        self.conv3 = nn.Conv2d(4, 8, 3, 1, 1)
        self.conv4 = nn.Conv2d(8, 8, 3, 2, 1)
        self.vec = nn.Linear(self.width, 16)
        self.gru = nn.GRU(144, HIDDEN)
        self.fc1 = nn.Linear(HIDDEN, 30)
        self.fc2 = nn.Linear(30, 30)
        self.fc3 = nn.Linear(30, 3)

    def features(self, frame, vector):
        """frame (N, 1, S, S) after the frame normalisation, vector (N, 10) -> (N, 144)."""
        u = (frame - self.norm.image_offset) * self.norm.image_scale
        x = torch.tanh(self.conv1(u))
        x = torch.tanh(self.conv2(x))
        x = torch.tanh(self.conv3(x))
        x = torch.tanh(self.conv4(x))
        return torch.cat([x.reshape(x.shape[0], 128), torch.tanh(self.vec(self.vector_u(vector)))], 1)

    def vector_u(self, vector):
        """The vector branch's input: normalised, the first `width`, the terminal altitude
        through tanh (flight::normalise_inputs)."""
        v = (vector - self.norm.vector_offset) * self.norm.vector_scale
        if self.width < VECTOR:
            return v[:, :self.width]
        return torch.cat([v[:, :TERMINAL], torch.tanh(v[:, TERMINAL:])], 1)

    def head(self, h):
        return self.fc3(torch.tanh(self.fc2(torch.tanh(self.fc1(h)))))

    def forward(self, frame, vector, h):
        """One step, batch 1 (the exported graph): (1, 1, S, S), (1, 10), (1, 73) ->
        action (1, 3), h_next (1, 73). Constant shapes, so the graph has no shape ops."""
        u = (frame - self.norm.image_offset) * self.norm.image_scale
        x = torch.tanh(self.conv4(torch.tanh(self.conv3(torch.tanh(self.conv2(torch.tanh(self.conv1(u))))))))
        g = torch.cat([x.reshape(1, 128), torch.tanh(self.vec(self.vector_u(vector)))], 1).reshape(1, 1, 144)
        _, h_next = self.gru(g, h.reshape(1, 1, HIDDEN))
        h_next = h_next.reshape(1, HIDDEN)
        return self.head(h_next), h_next

    def sequence(self, frames, vectors, h0, keep):
        """Training: frames (T, B, 1, S, S), vectors (T, B, 10), h0 (B, 73), keep (T, B)
        (0 where an episode starts) -> actions (T, B, 3), the last state (B, 73)."""
        T, B = keep.shape
        x = self.features(frames.reshape(T * B, 1, IMAGE, IMAGE), vectors.reshape(T * B, -1)).reshape(T, B, 144)
        h, outs = h0, []
        for t in range(T):
            _, h1 = self.gru(x[t:t + 1], (h * keep[t, :, None]).unsqueeze(0))
            h = h1[0]
            outs.append(self.head(h))
        return torch.stack(outs), h


def export_onnx(model, path):
    """The one-step graph under the contract's names (opset 13, initializers = parameter
    names; the GRU's W, R, B folded by torch.onnx.export)."""
    model.eval()
    args = (torch.zeros(1, 1, IMAGE, IMAGE), torch.zeros(1, VECTOR), torch.zeros(1, HIDDEN))
    torch.onnx.export(model, args, str(path), input_names=["frame", "vector", "h"], output_names=["action", "h_next"],
                      opset_version=13, do_constant_folding=True)
