"""Field-like training scenes for the boll detector: a late-season, undefoliated cotton canopy
seen from the rover's camera (looking down from 1.83 m) or obliquely across the rows, as people
photograph cotton, with labelled open bolls and the white things that are not bolls.

Scene content (painter's order, farthest first; every open boll keeps an id map of its pixels so
its visible share after occlusion is known):
  - sky (clear gradient or overcast) with fractal clouds, a far-field canopy band or tree line,
    soil (brown, grey, pale) in the down view;
  - palmate 3-5-lobed leaves with veins, shading and the colour spread of a late canopy (green,
    yellowing, dried brown, reddish), stems and branches;
  - open bolls: real boll crops cut from photographs (copy-paste with a feathered polygon mask,
    scale, rotation and colour jitter; see load_real_bolls) and procedural bolls (4-5 locks of
    fibrous lint in a dark brown bur with pointed bracts);
  - hard negatives, never labelled: green closed bolls, partly open bolls (a sliver of lint:
    counted neither way), flowers (cream, white, pink), glare on leaves, pale soil, plastic;
  - light and camera: sun with cast shadows or overcast, exposure, white balance, vignetting,
    defocus, motion blur, sensor noise, JPEG.

Labels: an open boll is labelled when at least `min_visible` of it shows and its visible box is
at least `min_size` px; between `ignore_visible` and that it is a difficult box (counted neither
way, as render_dataset's ignore/).  The box is the bounding box of its visible pixels, as a
person draws it.  Everything is drawn from one numpy Generator: the same seed gives the same
scene.
"""

import math

import cv2
import numpy as np


class SceneConfig:
    """Ranges of the scene generator (defaults used for the shipped field model)."""

    def __init__(self, **kw):
        self.sizes = [(1280, 720), (960, 720), (720, 960), (1024, 768), (768, 1024), (1280, 960)]
        self.p_oblique = 0.55        # oblique / side view across the canopy, else the rover's down view
        self.p_real_boll = 0.6       # share of open bolls pasted from real crops (when any are given)
        self.bolls = (2, 30)         # open bolls per scene
        self.max_leaves = 700        # leaves per scene at most
        self.boll_px = (10.0, 0.6)   # boll size: min px, max as a share of the image's short side
        self.min_visible = 0.45      # labelled from this visible share
        self.ignore_visible = 0.15   # difficult between this and min_visible
        self.min_size = 6.0          # [px] smallest labelled visible box side
        self.p_empty = 0.08          # scenes without open bolls (only distractors)
        for k, v in kw.items():
            if not hasattr(self, k):
                raise KeyError(k)
            setattr(self, k, v)


# ------------------------------------------------------------------------------ noise, colour
def fractal_noise(rng, h, w, octaves=5, base=4):
    """Smooth noise in 0..1 (sum of upsampled random grids)."""
    out = np.zeros((h, w), np.float32)
    amp, total = 1.0, 0.0
    for o in range(octaves):
        gh, gw = base * 2 ** o, base * 2 ** o * w // max(h, 1) + 1
        g = rng.random((max(gh, 2), max(gw, 2))).astype(np.float32)
        out += amp * cv2.resize(g, (w, h), interpolation=cv2.INTER_CUBIC)
        total += amp
        amp *= 0.55
    out /= total
    lo, hi = out.min(), out.max()
    return (out - lo) / max(hi - lo, 1e-6)


def hsv_colour(h, s, v):
    """BGR float colour from OpenCV HSV (h 0..180, s, v 0..255)."""
    c = cv2.cvtColor(np.uint8([[[np.clip(h, 0, 179), np.clip(s, 0, 255), np.clip(v, 0, 255)]]]),
                     cv2.COLOR_HSV2BGR)[0, 0]
    return c.astype(np.float32)


def leaf_colour(rng):
    """A late-season leaf: mostly green, some yellowing, dried brown or reddish."""
    r = rng.random()
    if r < 0.62:
        return hsv_colour(rng.uniform(34, 60), rng.uniform(90, 230), rng.uniform(50, 190))
    if r < 0.78:
        return hsv_colour(rng.uniform(20, 33), rng.uniform(110, 220), rng.uniform(110, 210))
    if r < 0.93:
        return hsv_colour(rng.uniform(8, 20), rng.uniform(70, 190), rng.uniform(50, 150))
    return hsv_colour(rng.uniform(0, 8), rng.uniform(90, 200), rng.uniform(50, 140))


# ------------------------------------------------------------------------------ shapes
def palmate_polygon(rng, cx, cy, radius, angle):
    """Outline of a 3-5-lobed palmate leaf (N x 2 int32) and its lobe tips."""
    lobes = int(rng.integers(3, 6))
    depth = rng.uniform(0.25, 0.6)
    pts, tips = [], []
    n = 12 * lobes
    spread = rng.uniform(1.4, 2.0) * math.pi  # lobes over this arc; the rest is the stalk notch
    for i in range(n + 1):
        t = i / n
        a = angle - spread / 2 + spread * t
        lobe = abs(math.sin(math.pi * t * lobes))
        r = radius * (1 - depth + depth * lobe ** 0.6)
        pts.append((cx + r * math.cos(a), cy + r * math.sin(a)))
        if i % 12 == 6:
            tips.append((cx + r * math.cos(a), cy + r * math.sin(a)))
    pts.append((cx, cy))
    return np.array(pts, np.int32), tips


def ellipse_poly(cx, cy, ax, ay, angle_deg):
    return cv2.ellipse2Poly((int(cx), int(cy)), (max(1, int(ax)), max(1, int(ay))), int(angle_deg), 0, 360, 10)


class Canvas:
    """The image being painted (float BGR), the open-boll id map and the drawn area per id."""

    def __init__(self, h, w):
        self.img = np.zeros((h, w, 3), np.float32)
        self.ids = np.zeros((h, w), np.int32)
        self.area = {}
        self.h, self.w = h, w

    def paint(self, mask, colour, boll_id=0, alpha=None):
        """Paint `colour` (BGR, or an H x W x 3 image) where mask (uint8 0/255) is set; `alpha`
        (float 0..1, H x W) blends.  Painted pixels belong to boll_id (0 = occluder).  Only the
        mask's bounding rectangle is touched."""
        x, y, w, h = cv2.boundingRect((mask > 0).astype(np.uint8))
        if w == 0 or h == 0:
            return
        sl = (slice(y, y + h), slice(x, x + w))
        region, ids = self.img[sl], self.ids[sl]
        src = colour[sl] if np.ndim(colour) == 3 else colour
        if alpha is None:
            m = mask[sl] > 0
            region[m] = src[m] if np.ndim(colour) == 3 else src
        else:
            a = alpha[sl][..., None]
            region[:] = region * (1 - a) + src * a
            m = alpha[sl] > 0.5
        ids[m] = boll_id
        if boll_id:
            self.area[boll_id] = self.area.get(boll_id, 0) + int(m.sum())


# ------------------------------------------------------------------------------ real boll crops
def load_real_bolls(dirs, max_per_image=40, min_side=12):
    """Real open-boll crops (BGR uint8, alpha float 0..1) cut from YOLO-segmentation-labelled
    photographs (class 0 polygons; box lines give an elliptic mask).  `dirs`: YOLO-layout
    directories (DIR/images, DIR/labels)."""
    from .data import list_images
    crops = []
    for d in dirs:
        for _stem, ip, lp in list_images(d):
            img = cv2.imread(ip, cv2.IMREAD_COLOR)
            if img is None:
                continue
            h, w = img.shape[:2]
            try:
                lines = open(lp).read().split("\n")
            except OSError:
                continue
            n = 0
            for line in lines:
                p = line.split()
                if len(p) < 5 or p[0] != "0" or n >= max_per_image:
                    continue
                v = np.array(p[1:], np.float64)
                if len(v) == 4:
                    cx, cy, bw, bh = v * [w, h, w, h]
                    poly = ellipse_poly(cx, cy, bw / 2, bh / 2, 0)
                elif len(v) >= 6 and len(v) % 2 == 0:
                    poly = np.round(v.reshape(-1, 2) * [w, h]).astype(np.int32)
                else:
                    continue
                x0, y0 = poly.min(0)
                x1, y1 = poly.max(0)
                if min(x1 - x0, y1 - y0) < min_side:
                    continue
                pad = 3
                x0, y0 = max(0, x0 - pad), max(0, y0 - pad)
                x1, y1 = min(w, x1 + pad + 1), min(h, y1 + pad + 1)
                mask = np.zeros((y1 - y0, x1 - x0), np.uint8)
                cv2.fillPoly(mask, [poly - [x0, y0]], 255)
                alpha = cv2.GaussianBlur(mask.astype(np.float32) / 255.0, (0, 0), 1.0)
                crops.append((img[y0:y1, x0:x1].copy(), alpha))
                n += 1
    return crops


# ------------------------------------------------------------------------------ the generator
class SceneGenerator:
    def __init__(self, real_bolls=(), cfg=None):
        self.real = list(real_bolls)
        self.cfg = cfg or SceneConfig()

    def generate(self, rng):
        """(BGR uint8 image, labelled boxes N x 4 px, difficult boxes M x 4 px)."""
        cfg = self.cfg
        w, h = cfg.sizes[int(rng.integers(len(cfg.sizes)))]
        cv_ = Canvas(h, w)
        oblique = rng.random() < cfg.p_oblique
        horizon = self._background(cv_, rng, oblique)
        # Depth-ordered objects: leaves, stems, bolls, distractors, painted far to near.
        n_bolls = 0 if rng.random() < cfg.p_empty else int(rng.integers(cfg.bolls[0], cfg.bolls[1] + 1))
        short = min(w, h)
        size_hi = cfg.boll_px[1] * short
        # One scale for the scene (bolls of one field photograph are of similar size) with spread.
        scene_size = math.exp(rng.uniform(math.log(cfg.boll_px[0] * 1.3), math.log(size_hi * 0.7)))
        leaf_scale = scene_size * rng.uniform(0.7, 1.6)
        # Leaves to cover the frame about 1-3 times over; late-season bolls sit mostly on top.
        n_leaves = int(rng.uniform(0.6, 2.2) * w * h / (math.pi * leaf_scale ** 2 * 0.55))
        n_leaves = min(n_leaves, cfg.max_leaves)
        objs = [("leaf", rng.random()) for _ in range(n_leaves)]
        objs += [("stem", rng.random()) for _ in range(int(rng.integers(3, 14)))]
        objs += [("boll", rng.uniform(0.35, 1.0) ** 0.6) for _ in range(n_bolls)]
        for kind, count in (("closed", (0, 10)), ("partly", (0, 4)), ("flower", (0, 4)),
                            ("glare", (0, 8)), ("plastic", (0, 2)), ("soilpatch", (0, 2))):
            objs += [(kind, rng.random()) for _ in range(int(rng.integers(count[0], count[1] + 1)))]
        objs.sort(key=lambda o: o[1])
        bolls, partly = {}, []
        next_id = 1
        for kind, depth in objs:
            y_lo = horizon if oblique else 0
            cy = rng.uniform(y_lo, h)
            cx = rng.uniform(0, w)
            # Perspective in oblique views: nearer (lower) objects are larger.
            persp = (0.35 + 0.9 * (cy - y_lo) / max(1, h - y_lo)) if oblique else 1.0
            if kind == "leaf":
                self._leaf(cv_, rng, cx, cy, leaf_scale * persp * rng.uniform(0.5, 1.3))
            elif kind == "stem":
                self._stem(cv_, rng, cx, cy, leaf_scale * persp)
            elif kind == "boll":
                s = float(np.clip(scene_size * persp * math.exp(rng.normal(0, 0.3)), cfg.boll_px[0] * 0.8, size_hi))
                if self.real and rng.random() < cfg.p_real_boll and self._real_boll(cv_, rng, cx, cy, s, next_id):
                    pass
                else:
                    self._boll(cv_, rng, cx, cy, s, next_id)
                bolls[next_id] = True
                next_id += 1
            elif kind == "closed":
                self._closed_boll(cv_, rng, cx, cy, scene_size * persp * rng.uniform(0.5, 0.9))
            elif kind == "partly":
                box = self._partly_open(cv_, rng, cx, cy, scene_size * persp * rng.uniform(0.6, 0.9))
                partly.append(box)
            elif kind == "flower":
                self._flower(cv_, rng, cx, cy, scene_size * persp * rng.uniform(0.5, 1.0))
            elif kind == "glare":
                self._glare(cv_, rng, cx, cy, leaf_scale * persp * rng.uniform(0.1, 0.4))
            elif kind == "plastic":
                self._plastic(cv_, rng, cx, cy, scene_size * persp * rng.uniform(0.8, 3.0))
            elif kind == "soilpatch":
                self._soil_patch(cv_, rng, cx, cy, leaf_scale * persp * rng.uniform(0.5, 2.0))
        cv_.img *= (1 + 0.12 * (fractal_noise(rng, h // 2, w // 2, octaves=2, base=64) - 0.5))[
            np.arange(h) // 2][:, np.arange(w) // 2][..., None]  # leaf mottling
        self._light(cv_, rng, leaf_scale, horizon if oblique else 0)
        labelled, difficult = self._labels(cv_, bolls)
        difficult = np.concatenate([difficult, np.array(partly, np.float64).reshape(-1, 4)], 0)
        img = self._camera(cv_.img, rng)
        return img, labelled, difficult

    # ---------------------------------------------------------------- background
    def _background(self, cv_, rng, oblique):
        h, w = cv_.h, cv_.w
        soil_col = hsv_colour(rng.uniform(8, 22), rng.uniform(30, 120), rng.uniform(60, 200))
        n = fractal_noise(rng, h, w, base=int(rng.integers(3, 9)))
        cv_.img[:] = soil_col * (0.6 + 0.7 * n[..., None])
        if not oblique:
            return 0
        horizon = int(h * rng.uniform(0.05, 0.55)) if rng.random() < 0.85 else 0
        if horizon <= 0:
            return 0
        # Sky: clear blue gradient, hazy or overcast white-grey; fractal clouds.
        y = np.linspace(0, 1, horizon, dtype=np.float32)[:, None, None]
        r = rng.random()
        if r < 0.45:
            top = hsv_colour(rng.uniform(98, 112), rng.uniform(90, 200), rng.uniform(170, 240))
            bottom = hsv_colour(rng.uniform(95, 110), rng.uniform(20, 80), rng.uniform(210, 255))
        elif r < 0.75:
            top = hsv_colour(rng.uniform(95, 110), rng.uniform(10, 60), rng.uniform(200, 250))
            bottom = hsv_colour(rng.uniform(95, 110), rng.uniform(0, 30), rng.uniform(220, 255))
        else:
            g = rng.uniform(150, 250)
            top = np.float32([g, g, g]) * rng.uniform(0.9, 1.0)
            bottom = np.float32([g, g, g])
        sky = top * (1 - y) + bottom * y
        sky = np.broadcast_to(sky, (horizon, w, 3)).copy()
        cloud = fractal_noise(rng, horizon, w, base=int(rng.integers(2, 6)))
        cover = rng.uniform(0.2, 0.85)
        a = np.clip((cloud - (1 - cover)) / 0.25, 0, 1) * rng.uniform(0.6, 1.0)
        cwhite = np.float32([1, 1, 1]) * rng.uniform(215, 255) * (0.85 + 0.15 * cloud[..., None])
        sky = sky * (1 - a[..., None]) + cwhite * a[..., None]
        cv_.img[:horizon] = sky
        # Far field: a band of distant canopy (small-scale dark texture) or a tree line.
        band = int(h * rng.uniform(0.02, 0.15))
        y0 = max(0, horizon - int(band * rng.uniform(0.0, 0.8)))
        y1 = min(h, y0 + band)
        if y1 > y0:
            col = leaf_colour(rng) * rng.uniform(0.5, 0.9)
            tex = fractal_noise(rng, y1 - y0, w, base=int(rng.integers(8, 20)))
            top_edge = (fractal_noise(rng, 1, w, base=6)[0] * band * 0.6).astype(int)
            far = col * (0.55 + 0.7 * tex[..., None])
            rows = np.arange(y1 - y0)[:, None]
            m = rows >= top_edge[None, :]
            cv_.img[y0:y1][m] = far[m]
            # White specks of far-away open bolls: unlabelled, as a person would not box them.
            if rng.random() < 0.6:
                k = int(rng.integers(20, 200))
                xs = rng.integers(0, w, k)
                ys = rng.integers(y0, y1, k)
                for x_, y_ in zip(xs, ys):
                    cv2.circle(cv_.img, (int(x_), int(y_)), int(rng.integers(1, 3)),
                               (rng.uniform(200, 250),) * 3, -1)
        return horizon

    # ---------------------------------------------------------------- canopy
    def _leaf(self, cv_, rng, cx, cy, radius):
        radius = max(3.0, radius)
        poly, tips = palmate_polygon(rng, cx, cy, radius, rng.uniform(0, 2 * math.pi))
        x0, y0 = np.maximum(poly.min(0) - 2, 0)
        x1, y1 = np.minimum(poly.max(0) + 3, [cv_.w, cv_.h])
        if x1 <= x0 or y1 <= y0:
            return
        mask = np.zeros((y1 - y0, x1 - x0), np.uint8)
        cv2.fillPoly(mask, [poly - [x0, y0]], 255)
        col = leaf_colour(rng)
        # Shading across the leaf (light from one side) and a little mottling.
        yy = np.arange(y0, y1, dtype=np.float32)[:, None]
        xx = np.arange(x0, x1, dtype=np.float32)[None, :]
        a = rng.uniform(0, 2 * math.pi)
        shade = 1 + rng.uniform(0.1, 0.35) * ((xx - cx) * math.cos(a) + (yy - cy) * math.sin(a)) / radius
        patch = col * shade[..., None]
        vein = np.zeros_like(mask)
        for tx, ty in tips:
            cv2.line(vein, (int(cx - x0), int(cy - y0)), (int(tx - x0), int(ty - y0)), 255,
                     max(1, int(radius / 40)))
        vc = 1.25 if rng.random() < 0.7 else 0.75
        patch[vein > 0] *= vc
        region = cv_.img[y0:y1, x0:x1]
        m = mask > 0
        region[m] = patch[m]
        cv_.ids[y0:y1, x0:x1][m] = 0

    def _stem(self, cv_, rng, cx, cy, scale):
        col = hsv_colour(rng.uniform(0, 25), rng.uniform(60, 200), rng.uniform(40, 140))
        pts = [(cx, cy)]
        a = rng.uniform(0, 2 * math.pi)
        for _ in range(int(rng.integers(2, 6))):
            a += rng.normal(0, 0.4)
            step = scale * rng.uniform(0.5, 1.5)
            pts.append((pts[-1][0] + step * math.cos(a), pts[-1][1] + step * math.sin(a)))
        mask = np.zeros((cv_.h, cv_.w), np.uint8)
        cv2.polylines(mask, [np.array(pts, np.int32)], False, 255, max(1, int(scale * rng.uniform(0.03, 0.1))))
        cv_.paint(mask, col)

    # ---------------------------------------------------------------- bolls
    def _real_boll(self, cv_, rng, cx, cy, size, boll_id):
        """A real crop pasted at `size` px; False (nothing drawn) when that would enlarge the crop
        more than 2.5 times (a blurred blob teaches nothing)."""
        crop, alpha = self.real[int(rng.integers(len(self.real)))]
        ch, cw = crop.shape[:2]
        s = size / max(ch, cw)
        if s > 2.5:
            return False
        ang = rng.uniform(-180, 180)
        flip = rng.random() < 0.5
        if flip:
            crop, alpha = crop[:, ::-1], alpha[:, ::-1]
        m = cv2.getRotationMatrix2D((cw / 2, ch / 2), ang, s)
        cos, sin = abs(m[0, 0]), abs(m[0, 1])
        nw, nh = int(ch * sin + cw * cos) + 2, int(ch * cos + cw * sin) + 2
        m[0, 2] += nw / 2 - cw / 2
        m[1, 2] += nh / 2 - ch / 2
        interp = cv2.INTER_AREA if s < 1 else cv2.INTER_LINEAR
        rc = cv2.warpAffine(np.ascontiguousarray(crop), m, (nw, nh), flags=interp, borderMode=cv2.BORDER_REPLICATE)
        ra = cv2.warpAffine(np.ascontiguousarray(alpha), m, (nw, nh), flags=cv2.INTER_LINEAR)
        # Colour jitter: brightness, warm/cool tint, contrast.
        rcf = rc.astype(np.float32) * rng.uniform(0.75, 1.15) * rng.uniform(0.92, 1.08, 3).astype(np.float32)
        mean = rcf.mean()
        rcf = (rcf - mean) * rng.uniform(0.8, 1.25) + mean
        self._blend(cv_, rcf, ra, cx - nw / 2, cy - nh / 2, boll_id)
        return True

    def _blend(self, cv_, patch, alpha, x, y, boll_id):
        """Alpha-blend a patch with its top-left corner at (x, y), clipped to the image."""
        x, y = int(round(x)), int(round(y))
        ph, pw = alpha.shape
        x0, y0, x1, y1 = max(0, x), max(0, y), min(cv_.w, x + pw), min(cv_.h, y + ph)
        if x1 <= x0 or y1 <= y0:
            return
        a = alpha[y0 - y:y1 - y, x0 - x:x1 - x]
        p = patch[y0 - y:y1 - y, x0 - x:x1 - x]
        region = cv_.img[y0:y1, x0:x1]
        region[:] = region * (1 - a[..., None]) + p * a[..., None]
        m = a > 0.5
        cv_.ids[y0:y1, x0:x1][m] = boll_id
        if boll_id:
            cv_.area[boll_id] = cv_.area.get(boll_id, 0) + int(m.sum())

    def _boll(self, cv_, rng, cx, cy, size, boll_id):
        """A procedural open boll: bur with bracts behind 4-5 locks of lint."""
        r = size / 2.0
        pad = int(r * 0.6) + 3
        n = int(2 * r) + 2 * pad
        patch = np.zeros((n, n, 3), np.float32)
        alpha = np.zeros((n, n), np.float32)
        c = n / 2.0
        rot = rng.uniform(0, 2 * math.pi)
        # Bur and bracts: dark brown pointed star.
        bur = hsv_colour(rng.uniform(5, 20), rng.uniform(80, 200), rng.uniform(30, 100))
        k = int(rng.integers(4, 6))
        star = []
        for i in range(2 * k):
            a = rot + math.pi * i / k
            rr = r * (rng.uniform(1.0, 1.25) if i % 2 == 0 else rng.uniform(0.45, 0.6))
            star.append((c + rr * math.cos(a), c + rr * math.sin(a)))
        sm = np.zeros((n, n), np.uint8)
        cv2.fillPoly(sm, [np.array(star, np.int32)], 255)
        patch[sm > 0] = bur
        alpha[sm > 0] = 1.0
        # Locks: white ellipses around the centre, shaded towards their edges, fibre texture.
        lint = np.float32([1, 1, 1]) * rng.uniform(205, 250) * rng.uniform(0.94, 1.0, 3).astype(np.float32)
        fib = cv2.GaussianBlur(rng.random((n, n)).astype(np.float32), (0, 0), max(0.6, r / 18))
        fib = (fib - fib.mean()) / max(fib.std(), 1e-6)
        locks = int(rng.integers(4, 6))
        lock_mask = np.zeros((n, n), np.uint8)
        open_ = rng.uniform(0.25, 0.45)
        for i in range(locks):
            a = rot + 2 * math.pi * (i + rng.uniform(-0.1, 0.1)) / locks + math.pi / k
            lx, ly = c + open_ * r * math.cos(a), c + open_ * r * math.sin(a)
            lm = np.zeros((n, n), np.uint8)
            cv2.ellipse(lm, (int(lx), int(ly)), (max(1, int(r * rng.uniform(0.5, 0.62))),
                                                 max(1, int(r * rng.uniform(0.4, 0.5)))),
                        math.degrees(a), 0, 360, 255, -1)
            dist = cv2.distanceTransform(lm, cv2.DIST_L2, 3)
            shade = np.clip(dist / max(1.0, r * 0.3), 0, 1) ** 0.5
            m = lm > 0
            val = (0.62 + 0.38 * shade) * (1 + 0.06 * fib)
            patch[m] = lint * val[m][:, None]
            alpha[m] = 1.0
            lock_mask |= lm
        # Light from one side across the whole boll.
        yy, xx = np.mgrid[0:n, 0:n].astype(np.float32)
        a = rng.uniform(0, 2 * math.pi)
        patch *= (1 + rng.uniform(0.05, 0.25) * ((xx - c) * math.cos(a) + (yy - c) * math.sin(a)) / r)[..., None]
        alpha = cv2.GaussianBlur(alpha, (0, 0), 0.7)
        self._blend(cv_, patch, alpha, cx - c, cy - c, boll_id)

    def _closed_boll(self, cv_, rng, cx, cy, size):
        r = max(3.0, size / 2)
        col = hsv_colour(rng.uniform(30, 55), rng.uniform(100, 220), rng.uniform(60, 180))
        n = int(3 * r) + 4
        c = n / 2.0
        mask = np.zeros((n, n), np.uint8)
        ang = rng.uniform(0, 360)
        cv2.ellipse(mask, (int(c), int(c)), (int(r * 0.8), int(r)), ang, 0, 360, 255, -1)
        # Pointed tip.
        t = math.radians(ang - 90)
        tri = [(c + 1.3 * r * math.cos(t), c + 1.3 * r * math.sin(t)),
               (c + 0.5 * r * math.cos(t + 1.2), c + 0.5 * r * math.sin(t + 1.2)),
               (c + 0.5 * r * math.cos(t - 1.2), c + 0.5 * r * math.sin(t - 1.2))]
        cv2.fillPoly(mask, [np.array(tri, np.int32)], 255)
        dist = cv2.distanceTransform(mask, cv2.DIST_L2, 3)
        shade = 0.7 + 0.5 * np.clip(dist / r, 0, 1)[..., None]
        alpha = (mask > 0).astype(np.float32)
        self._blend(cv_, col * shade, alpha, cx - c, cy - c, 0)

    def _partly_open(self, cv_, rng, cx, cy, size):
        """A cracking boll: green-brown with a sliver of lint (a difficult box)."""
        self._closed_boll(cv_, rng, cx, cy, size)
        r = size / 2
        mask = np.zeros((cv_.h, cv_.w), np.uint8)
        cv2.ellipse(mask, (int(cx), int(cy)), (max(1, int(r * 0.5)), max(1, int(r * 0.15))),
                    rng.uniform(0, 360), 0, 360, 255, -1)
        cv_.paint(mask, np.float32([1, 1, 1]) * rng.uniform(200, 245))
        return [cx - r, cy - r, cx + r, cy + r]

    def _flower(self, cv_, rng, cx, cy, size):
        r = max(3.0, size / 2)
        kind = rng.random()
        if kind < 0.45:
            col = hsv_colour(rng.uniform(20, 30), rng.uniform(20, 90), rng.uniform(210, 250))   # cream
        elif kind < 0.75:
            col = np.float32([1, 1, 1]) * rng.uniform(215, 250)                                # white
        else:
            col = hsv_colour(rng.uniform(150, 175), rng.uniform(60, 170), rng.uniform(150, 230))  # pink
        mask = np.zeros((cv_.h, cv_.w), np.uint8)
        rot = rng.uniform(0, 360)
        for i in range(5):
            a = math.radians(rot + 72 * i)
            cv2.ellipse(mask, (int(cx + 0.45 * r * math.cos(a)), int(cy + 0.45 * r * math.sin(a))),
                        (max(1, int(0.55 * r)), max(1, int(0.35 * r))), math.degrees(a), 0, 360, 255, -1)
        dist = cv2.distanceTransform(mask, cv2.DIST_L2, 3)
        cv_.paint(mask, col * (0.8 + 0.2 * np.clip(dist / r * 3, 0, 1))[..., None])
        centre = np.zeros_like(mask)
        cv2.circle(centre, (int(cx), int(cy)), max(1, int(0.18 * r)), 255, -1)
        cv_.paint(centre, hsv_colour(rng.uniform(15, 30), 200, rng.uniform(120, 220)))

    def _glare(self, cv_, rng, cx, cy, size):
        n = int(3 * size) + 4
        a = np.zeros((n, n), np.float32)
        cv2.ellipse(a, (n // 2, n // 2), (max(1, int(size)), max(1, int(size * rng.uniform(0.2, 0.6)))),
                    rng.uniform(0, 360), 0, 360, 1.0, -1)
        a = cv2.GaussianBlur(a, (0, 0), max(0.8, size / 3)) * rng.uniform(0.5, 0.95)
        self._blend(cv_, np.full((n, n, 3), (250, 252, 255), np.float32), a, cx - n // 2, cy - n // 2, 0)

    def _plastic(self, cv_, rng, cx, cy, size):
        pts = []
        k = int(rng.integers(5, 10))
        for i in range(k):
            a = 2 * math.pi * i / k + rng.uniform(-0.3, 0.3)
            rr = size / 2 * rng.uniform(0.4, 1.0)
            pts.append((cx + rr * math.cos(a), cy + rr * math.sin(a)))
        mask = np.zeros((cv_.h, cv_.w), np.uint8)
        cv2.fillPoly(mask, [np.array(pts, np.int32)], 255)
        g = rng.uniform(190, 250)
        yy = np.linspace(0.85, 1.05, cv_.h, dtype=np.float32)[:, None, None]
        col = np.float32([g, g, g]) * rng.uniform(0.95, 1.0, 3).astype(np.float32)
        cv_.paint(mask, np.broadcast_to(col * yy, (cv_.h, cv_.w, 3)))

    def _soil_patch(self, cv_, rng, cx, cy, size):
        mask = np.zeros((cv_.h, cv_.w), np.uint8)
        cv2.ellipse(mask, (int(cx), int(cy)), (max(2, int(size)), max(2, int(size * rng.uniform(0.3, 0.8)))),
                    rng.uniform(0, 360), 0, 360, 255, -1)
        col = hsv_colour(rng.uniform(10, 25), rng.uniform(10, 60), rng.uniform(160, 230))
        cv_.paint(mask, col)

    # ---------------------------------------------------------------- light, labels, camera
    def _light(self, cv_, rng, leaf_scale, horizon):
        """Sun (cast leaf shadows on the ground and canopy, below the horizon) or overcast."""
        h, w = cv_.h, cv_.w
        if rng.random() < 0.6:  # sun: cast shadows of leaves above the scene
            sh = np.zeros((h, w), np.uint8)
            for _ in range(int(w * h / 30000 * rng.uniform(0.5, 2.0))):
                poly, _ = palmate_polygon(rng, rng.uniform(0, w), rng.uniform(0, h),
                                          leaf_scale * rng.uniform(0.8, 2.0), rng.uniform(0, 6.3))
                cv2.fillPoly(sh, [poly], 255)
            sh[:horizon] = 0
            s = cv2.GaussianBlur(sh.astype(np.float32) / 255, (0, 0), max(1.0, leaf_scale * 0.08))
            cv_.img *= (1 - rng.uniform(0.3, 0.6) * s)[..., None]
            cv_.img *= rng.uniform(1.0, 1.25)
        else:  # overcast: flatter, lifted blacks
            mean = cv_.img.mean()
            cv_.img[:] = (cv_.img - mean) * rng.uniform(0.7, 0.95) + mean * rng.uniform(0.95, 1.1)

    def _labels(self, cv_, bolls):
        cfg = self.cfg
        labelled, difficult = [], []
        for i in bolls:
            drawn = cv_.area.get(i, 0)
            if drawn <= 0:
                continue
            ys, xs = np.nonzero(cv_.ids == i)
            if len(xs) == 0:
                continue
            vis = len(xs) / drawn
            box = [xs.min(), ys.min(), xs.max() + 1, ys.max() + 1]
            side = min(box[2] - box[0], box[3] - box[1])
            if vis >= cfg.min_visible and side >= cfg.min_size:
                labelled.append(box)
            elif vis >= cfg.ignore_visible and side >= 2:
                difficult.append(box)
        return (np.array(labelled, np.float64).reshape(-1, 4), np.array(difficult, np.float64).reshape(-1, 4))

    def _camera(self, img, rng):
        h, w = img.shape[:2]
        out = img * rng.uniform(0.7, 1.3)                                   # exposure
        out *= rng.uniform(0.88, 1.12, 3).astype(np.float32)                # white balance
        if rng.random() < 0.5:                                              # vignetting
            yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
            d = ((xx - w / 2) ** 2 + (yy - h / 2) ** 2) / (0.25 * (w * w + h * h))
            out *= (1 - rng.uniform(0.1, 0.35) * d)[..., None]
        out = np.clip(out, 0, 255)
        out = 255 * (out / 255) ** rng.uniform(0.8, 1.2)                    # tone curve
        out = out.astype(np.uint8)
        r = rng.random()
        if r < 0.25:                                                        # defocus
            out = cv2.GaussianBlur(out, (0, 0), rng.uniform(0.6, 2.0))
        elif r < 0.4:                                                       # motion blur
            k = int(rng.integers(3, 10))
            ker = np.zeros((k, k), np.float32)
            ker[k // 2, :] = 1.0 / k
            ker = cv2.warpAffine(ker, cv2.getRotationMatrix2D((k / 2 - 0.5, k / 2 - 0.5), rng.uniform(0, 180), 1), (k, k))
            out = cv2.filter2D(out, -1, ker / max(ker.sum(), 1e-6))
        noise = rng.normal(0, rng.uniform(1, 7), out.shape).astype(np.float32)  # sensor noise
        out = np.clip(out.astype(np.float32) + noise, 0, 255).astype(np.uint8)
        if rng.random() < 0.8:                                              # JPEG
            ok, buf = cv2.imencode(".jpg", out, [cv2.IMWRITE_JPEG_QUALITY, int(rng.integers(35, 96))])
            if ok:
                out = cv2.imdecode(buf, cv2.IMREAD_COLOR)
        return out


def write_scenes(out_dir, count, seed, real_dirs=(), cfg=None, log=None, part=(0, 1)):
    """A YOLO-layout set of `count` scenes (images/*.jpg, labels/*.txt, ignore/*.txt) in out_dir.
    Scene i depends only on (seed, i): part=(k, n) writes every n-th scene from k, so n processes
    can share the work.  Returns (real crops loaded, labelled boxes written)."""
    import os
    for sub in ("images", "labels", "ignore"):
        os.makedirs(os.path.join(out_dir, sub), exist_ok=True)
    gen = SceneGenerator(load_real_bolls(real_dirs) if real_dirs else (), cfg)
    n_boxes = 0
    for i in range(part[0], count, part[1]):
        rng = np.random.default_rng([seed, i])
        img, boxes, diff = gen.generate(rng)
        h, w = img.shape[:2]
        stem = "scene_%d_%05d" % (seed, i)
        cv2.imwrite(os.path.join(out_dir, "images", stem + ".jpg"), img, [cv2.IMWRITE_JPEG_QUALITY, 95])
        for sub, b in (("labels", boxes), ("ignore", diff)):
            with open(os.path.join(out_dir, sub, stem + ".txt"), "w") as f:
                for x0, y0, x1, y1 in b:
                    f.write("0 %.6f %.6f %.6f %.6f\n" % ((x0 + x1) / 2 / w, (y0 + y1) / 2 / h, (x1 - x0) / w, (y1 - y0) / h))
        n_boxes += len(boxes)
        if log and (i + 1) % 200 == 0:
            log("  scenes: %d/%d" % (i + 1, count))
    return len(gen.real), n_boxes
