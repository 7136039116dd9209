#!/usr/bin/env python3
"""A scr model folder (model.json + weights.pt, from `scr train` or scr-studio) in PyTorch.

weights.pt is LibTorch's C++ archive (torch::serialize::OutputArchive), a TorchScript module holding the
network's parameters and buffers under the C++ layer names (conv1a.weight, bn1a.running_mean, upconv6.weight,
...). `torch.jit.load` reads it; `CoordNet` below is the same network (engine/net/coord_net.cpp, the paper's
Table 1 with scr's `width`, `batch_norm` and `levels` options) as a plain torch.nn.Module whose state_dict
has exactly those names, so `load_state_dict` takes them all (strict); `LocalNet` is the "local" architecture.

    import scr_model
    net, config = scr_model.load("MODEL_DIR")                  # eval mode, float32, CPU
    coords = scr_model.predict(net, config, rgb)               # rgb: H x W x 3 uint8 at the model's input size
    # coords: H' x W' x 3 float32, world coordinates in metres (what scr's Model::predict returns; H' = H / 8
    # for the local network)

As a command: scr_model.py MODEL_DIR prints the tensors; with --input RGB.npy --out COORDS.npy it predicts
(RGB.npy: H x W x 3, values 0..255, any dtype, at the model's input size). Needs python3-torch and
python3-numpy (Debian: apt-get install python3-torch python3-numpy). docs/exports.md.
"""
import argparse
import json
import math
import os
import sys

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F


def _scaled(channels, width):
    # C++: std::max(4, std::lround(channels * width)); lround rounds halves away from zero.
    return max(4, int(math.floor(channels * width + 0.5)))


class CoordNet(nn.Module):
    """engine/net/coord_net.h: a DispNetS-like encoder-decoder; output relative to the scene centre."""

    def __init__(self, width=1.0, batch_norm=False, levels=7):
        super().__init__()
        if not 1 <= levels <= 7:
            raise ValueError("levels must be in [1, 7]")
        enc = [_scaled(c, width) for c in (32, 64, 128, 256, 512, 512, 512)]
        dec = [_scaled(c, width) for c in (512, 512, 256, 128, 64, 32, 16)]  # upconv6 .. upconv0
        kernels = (7, 5, 3, 3, 3, 3, 3)
        self.levels, self.batch_norm = levels, batch_norm
        c_in = 3
        for i in range(levels):
            k = kernels[i]
            setattr(self, f"conv{i + 1}a", nn.Conv2d(c_in, enc[i], k, stride=2, padding=k // 2))
            setattr(self, f"conv{i + 1}b", nn.Conv2d(enc[i], enc[i], k, stride=1, padding=k // 2))
            if batch_norm:
                setattr(self, f"bn{i + 1}a", nn.BatchNorm2d(enc[i]))
                setattr(self, f"bn{i + 1}b", nn.BatchNorm2d(enc[i]))
            c_in = enc[i]
        for k in range(levels - 1, -1, -1):
            c = dec[6 - k]
            setattr(self, f"upconv{k}", nn.ConvTranspose2d(c_in, c, 3, stride=2, padding=1, output_padding=1))
            skip = enc[k - 1] if k >= 1 else 0
            setattr(self, f"iconv{k}", nn.Conv2d(c + skip, c, 3, stride=1, padding=1))
            if batch_norm:
                setattr(self, f"bn_up{k}", nn.BatchNorm2d(c))
                setattr(self, f"bn_i{k}", nn.BatchNorm2d(c))
            c_in = c
        self.coord_pred = nn.Conv2d(c_in, 3, 3, stride=1, padding=1)

    def _bn(self, name, y):
        return getattr(self, name)(y) if self.batch_norm else y

    def forward(self, x):
        # Each upconv output is cropped to its shortcut's size (the last to the input's): any input size works.
        skips = []
        y = x
        for i in range(1, self.levels + 1):
            y = F.elu(self._bn(f"bn{i}a", getattr(self, f"conv{i}a")(y)))
            y = F.elu(self._bn(f"bn{i}b", getattr(self, f"conv{i}b")(y)))
            skips.append(y)
        for k in range(self.levels - 1, -1, -1):
            y = getattr(self, f"upconv{k}")(y)
            h, w = (skips[k - 1].shape[2:] if k >= 1 else x.shape[2:])
            y = F.elu(self._bn(f"bn_up{k}", y[:, :, :h, :w]))
            if k >= 1:
                y = torch.cat([y, skips[k - 1]], 1)
            y = F.elu(self._bn(f"bn_i{k}", getattr(self, f"iconv{k}")(y)))
        return self.coord_pred(y)


class LocalNet(nn.Module):
    """engine/net/coord_net.h, architecture "local": output stride 8, a 60-pixel receptive field."""

    def __init__(self, width=1.0, batch_norm=False):
        super().__init__()
        c1, c2, h = _scaled(64, width), _scaled(128, width), _scaled(256, width)
        self.batch_norm = batch_norm
        self.names = []
        for name, cin, cout, stride in (("conv1", 48, c1, 1), ("conv2", c1, c1, 1), ("conv3", c1, c2, 2),
                                        ("res1a", c2, c2, 1), ("res1b", c2, c2, 1)):
            setattr(self, name, nn.Conv2d(cin, cout, 3, stride=stride, padding=1))
            if batch_norm:
                setattr(self, "bn_" + name, nn.BatchNorm2d(cout))
            self.names.append(name)
        self.head1 = nn.Conv2d(c2, h, 1)
        self.head2 = nn.Conv2d(h, h, 1)
        self.coord_pred = nn.Conv2d(h, 3, 1)

    def _layer(self, name, y):
        y = getattr(self, name)(y)
        return getattr(self, "bn_" + name)(y) if self.batch_norm else y

    def forward(self, x):
        y = F.pixel_unshuffle(x, 4)
        for name in ("conv1", "conv2", "conv3"):
            y = F.relu(self._layer(name, y))
        y = F.relu(y + self._layer("res1b", F.relu(self._layer("res1a", y))))
        y = F.relu(self.head2(F.relu(self.head1(y))))
        return self.coord_pred(y)


def load(model_dir, map_location="cpu"):
    """(net in eval mode, the "model" section of model.json: architecture, width, batch_norm, levels, input size,
    centre)."""
    with open(os.path.join(model_dir, "model.json")) as f:
        config = json.load(f)["model"]
    if config.get("architecture", "table1") == "local":
        net = LocalNet(config["width"], config["batch_norm"])
    else:
        net = CoordNet(config["width"], config["batch_norm"], config.get("levels", 7))
    archive = torch.jit.load(os.path.join(model_dir, "weights.pt"), map_location=map_location)
    net.load_state_dict(archive.state_dict())  # strict: every name and shape must match
    return net.eval(), config


def predict(net, config, rgb):
    """H x W x 3 uint8 RGB at the model's input size -> H' x W' x 3 float32 world coordinates (metres): the
    input's size for table1, an eighth of it (the output stride) for local."""
    rgb = np.asarray(rgb)
    if rgb.shape != (config["input_height"], config["input_width"], 3):
        raise ValueError(f"the image is {rgb.shape}, the model takes "
                         f"({config['input_height']}, {config['input_width']}, 3); resize it first "
                         "(scr uses OpenCV's INTER_AREA)")
    x = torch.from_numpy(rgb.astype(np.float32)).permute(2, 0, 1)[None]
    x = (x / 255.0 - 0.5) / 0.25  # net::colors_to_tensor
    with torch.no_grad():
        y = net(x)[0].permute(1, 2, 0).numpy()
    return (y + np.asarray(config["centre"], dtype=np.float64)).astype(np.float32)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("model_dir")
    ap.add_argument("--input", help="H x W x 3 RGB image as .npy (0..255) at the model's input size")
    ap.add_argument("--out", help="write the predicted coordinates (H x W x 3 float32) as .npy")
    a = ap.parse_args()
    net, config = load(a.model_dir)
    if not a.input:
        for name, t in net.state_dict().items():
            print(f"{name} {tuple(t.shape)} {str(t.dtype).replace('torch.', '')}")
        print(f"{sum(p.numel() for p in net.parameters())} parameters; config {json.dumps(config)}")
        return 0
    coords = predict(net, config, np.load(a.input))
    if a.out:
        np.save(a.out, coords)
    else:
        print(coords.shape, float(np.nanmedian(coords[..., 2])))
    return 0


if __name__ == "__main__":
    sys.exit(main())
