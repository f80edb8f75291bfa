// SPDX-License-Identifier: MIT
// The report's live viewer: WebGL2 renders the print from its ink map and its gamut at any half
// angle of the viewing's sweep, with the model of the C renderer (src/render/render.c, src/report/webgl_tables.c):
//   pass 1, per gamut sample k:  A_k(h) = rho_d,k D(h) + rho_s,k S(alpha_k, h)   per channel,
//           D and S tabulated by the C code over a dense sweep of h (S over log alpha) and
//           interpolated linearly, as gp__viewer_eval does;
//   pass 2, per pixel:           the 16-sample multilinear blend of the pixel's ink over the
//           gamut grid (gp_gamut_blend), times 2^exposure, sRGB-encoded.
// Embedded verbatim into every report by gp_report_html_write; it fetches nothing. The page
// exposes window.glossprintViewer for scripted use (the browser tests drive it).
(function () {
  'use strict';

  const root = document.getElementById('gp-viewer');
  const status = document.getElementById('gp-viewer-status');
  const api = { ready: null, error: null };
  window.glossprintViewer = api;

  function fail(message) {
    api.error = message;
    if (status) status.textContent = 'The live viewer is not available: ' + message;
    if (root) root.classList.add('gp-viewer-failed');
  }

  function bytesOf(b64) {
    const bin = atob(b64);
    const out = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
    return out;
  }

  // Float32 arrays are embedded little-endian, the byte order of every WebGL platform.
  function floatsOf(b64) {
    const bytes = bytesOf(b64);
    return new Float32Array(bytes.buffer, bytes.byteOffset, bytes.length >> 2);
  }

  const VERTEX = `#version 300 es
in vec2 aPos;
void main() { gl_Position = vec4(aPos, 0.0, 1.0); }`;

  // One gamut sample's appearance at the current half angle (pass 1), the shader twin of
  // gp__viewer_eval: linear interpolation of S between nodes uniform in log(alpha).
  const APPEARANCE = `
uniform highp sampler2D uRhoD;
uniform highp sampler2D uRhoS;
uniform highp sampler2D uAlpha;
uniform highp sampler2D uSpec;
uniform vec3 uDiffuse;
uniform float uLogA0;
uniform float uLogStep;
uniform int uAlphas;
uniform int uRowWidth;
float specAt(float alpha, int ch) {
  float x = clamp((log(alpha) - uLogA0) / uLogStep, 0.0, float(uAlphas - 1));
  int i = min(int(x), uAlphas - 2);
  float u = x - float(i);
  float s0 = texelFetch(uSpec, ivec2(i, 0), 0)[ch];
  float s1 = texelFetch(uSpec, ivec2(i + 1, 0), 0)[ch];
  return s0 * (1.0 - u) + s1 * u;
}
vec3 sampleAppearance(int k) {
  ivec2 p = ivec2(k % uRowWidth, k / uRowWidth);
  vec3 rd = texelFetch(uRhoD, p, 0).rgb;
  vec3 rs = texelFetch(uRhoS, p, 0).rgb;
  vec3 al = texelFetch(uAlpha, p, 0).rgb;
  vec3 s = vec3(specAt(al.r, 0), specAt(al.g, 1), specAt(al.b, 2));
  return rd * uDiffuse + rs * s;
}`;

  const PASS1 = `#version 300 es
precision highp float;
precision highp int;
${APPEARANCE}
out vec4 outColor;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  outColor = vec4(sampleAppearance(p.y * uRowWidth + p.x), 1.0);
}`;

  // The multilinear blend of an ink over the gamut grid (gp_gamut_blend): with TWO_PASS the
  // samples' appearances come from pass 1's float texture, without (no renderable float
  // textures) each blend evaluates its 16 samples itself.
  function blendSource(twoPass) {
    return `
${twoPass ? 'uniform highp sampler2D uAppear;\nuniform int uRowWidth;' : APPEARANCE}
uniform highp sampler2D uLocate;
uniform ivec4 uCounts;
vec3 appearanceOf(int k) {
${twoPass ? '  return texelFetch(uAppear, ivec2(k % uRowWidth, k / uRowWidth), 0).rgb;'
          : '  return sampleAppearance(k);'}
}
vec3 blendInk(uvec4 ink) {
  ivec4 base;
  vec4 t;
  for (int c = 0; c < 4; c++) {
    vec2 l = texelFetch(uLocate, ivec2(int(ink[c]), c), 0).rg;
    base[c] = int(l.x + 0.5);
    t[c] = l.y;
  }
  vec3 acc = vec3(0.0);
  for (int a = 0; a < 2; a++)
    for (int b = 0; b < 2; b++)
      for (int c = 0; c < 2; c++)
        for (int d = 0; d < 2; d++) {
          float w = (a == 0 ? 1.0 - t.x : t.x) * (b == 0 ? 1.0 - t.y : t.y) *
                    (c == 0 ? 1.0 - t.z : t.z) * (d == 0 ? 1.0 - t.w : t.w);
          if (w == 0.0) continue;
          int k = (((base.x + a) * uCounts.y + base.y + b) * uCounts.z + base.z + c) * uCounts.w +
                  base.w + d;
          acc += w * appearanceOf(k);
        }
  return acc;
}`;
  }

  const SRGB = `
uniform float uGain;
uniform int uHeight;
float srgb(float v) {
  if (!(v > 0.0)) return 0.0;
  if (v >= 1.0) return 1.0;
  if (v <= 0.0031308) return 12.92 * v;
  return 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}
vec4 shown(vec3 v) {
  v = min(v, vec3(1.0)); // the display clips at 1 (glare), before the viewer's exposure
  v *= uGain;
  return vec4(srgb(v.r), srgb(v.g), srgb(v.b), 1.0);
}
ivec2 imagePixel() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  p.y = uHeight - 1 - p.y; // image rows run top to bottom, the canvas's bottom to top
  return p;
}`;

  // Pass 2: each distinct ink of the ink map, blended once (prints repeat their inks, so this
  // is far less work than blending every pixel). When the inks touch fewer samples than the
  // gamut has, they evaluate their samples themselves and pass 1 is skipped.
  function passInks(samplesPass) {
    return `#version 300 es
precision highp float;
precision highp int;
${blendSource(samplesPass)}
uniform highp usampler2D uInkList;
uniform int uInkRow;
out vec4 outColor;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  outColor = vec4(blendInk(texelFetch(uInkList, p, 0)), 1.0);
}`;
  }

  // Pass 3: every pixel shows its ink's appearance.
  const PASS_SHOW = `#version 300 es
precision highp float;
precision highp int;
${SRGB}
uniform highp usampler2D uIndex;
uniform highp sampler2D uInkAppear;
uniform int uInkRow;
out vec4 outColor;
void main() {
  int u = int(texelFetch(uIndex, imagePixel(), 0).r);
  outColor = shown(texelFetch(uInkAppear, ivec2(u % uInkRow, u / uInkRow), 0).rgb);
}`;

  // Without float render targets: one pass, every pixel blends its own ink.
  const PASS_SINGLE = `#version 300 es
precision highp float;
precision highp int;
${blendSource(false)}
${SRGB}
uniform highp usampler2D uInks;
out vec4 outColor;
void main() {
  outColor = shown(blendInk(texelFetch(uInks, imagePixel(), 0)));
}`;

  function compile(gl, type, source) {
    const s = gl.createShader(type);
    gl.shaderSource(s, source);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS))
      throw new Error('shader: ' + gl.getShaderInfoLog(s));
    return s;
  }

  function program(gl, fragment) {
    const p = gl.createProgram();
    gl.attachShader(p, compile(gl, gl.VERTEX_SHADER, VERTEX));
    gl.attachShader(p, compile(gl, gl.FRAGMENT_SHADER, fragment));
    gl.bindAttribLocation(p, 0, 'aPos');
    gl.linkProgram(p);
    if (!gl.getProgramParameter(p, gl.LINK_STATUS))
      throw new Error('program: ' + gl.getProgramInfoLog(p));
    const uniforms = {};
    const n = gl.getProgramParameter(p, gl.ACTIVE_UNIFORMS);
    for (let i = 0; i < n; i++) {
      const name = gl.getActiveUniform(p, i).name;
      uniforms[name] = gl.getUniformLocation(p, name);
    }
    return { p, u: uniforms };
  }

  function texture(gl, internal, format, type, width, height, data) {
    const t = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, t);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
    gl.texImage2D(gl.TEXTURE_2D, 0, internal, width, height, 0, format, type, data);
    return t;
  }

  // The cell of each 8-bit ink value on each axis, as gamut.c's locate(): base index and the
  // weight of the next level, clamped into the grid.
  function locateTable(levels) {
    const out = new Float32Array(256 * 4 * 2);
    for (let c = 0; c < 4; c++) {
      const v = levels[c], n = v.length;
      for (let x = 0; x < 256; x++) {
        let i = 0, t = 0;
        if (!(x > v[0])) { i = 0; t = 0; }
        else if (x >= v[n - 1]) { i = n - 2; t = 1; }
        else {
          let lo = 0, hi = n - 1;
          while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (v[mid] <= x) lo = mid; else hi = mid; }
          i = lo;
          t = (x - v[lo]) / (v[lo + 1] - v[lo]);
        }
        out[(c * 256 + x) * 2] = i;
        out[(c * 256 + x) * 2 + 1] = t;
      }
    }
    return out;
  }

  function start() {
    const dataNode = document.getElementById('gp-viewer-data');
    const canvas = document.getElementById('gp-canvas');
    if (!dataNode || !canvas) throw new Error('the report has no viewer data');
    const d = JSON.parse(dataNode.textContent);
    canvas.width = d.width;
    canvas.height = d.height;
    const gl = canvas.getContext('webgl2', {
      alpha: false, antialias: false, depth: false, premultipliedAlpha: false,
      preserveDrawingBuffer: true
    });
    if (!gl) throw new Error('this browser has no WebGL2');
    // '#single-pass' in the address forces the fallback for GPUs without float render targets.
    const twoPass = !!gl.getExtension('EXT_color_buffer_float') &&
                    !/single-pass/.test(window.location.hash);

    const K = d.samples, rowWidth = Math.min(K, 1024), rows = Math.ceil(K / rowWidth);
    const maxTex = gl.getParameter(gl.MAX_TEXTURE_SIZE);
    if (rows > maxTex || d.width > maxTex || d.height > maxTex)
      throw new Error('the gamut or the ink map is too large for this GPU');
    // Ward parameters, rho_d rgb, rho_s rgb, alpha rgb, of the samples the ink map's blends
    // use (the only ones embedded), into three RGBA32F textures; the others stay black.
    const params = floatsOf(d.params), idBytes = bytesOf(d.sample_ids);
    const ids = new Uint32Array(idBytes.buffer, idBytes.byteOffset, d.used);
    const planes = [0, 1, 2].map(() => new Float32Array(rowWidth * rows * 4));
    planes[2].fill(1);
    for (let n = 0; n < d.used; n++)
      for (let q = 0; q < 3; q++)
        for (let ch = 0; ch < 3; ch++) planes[q][ids[n] * 4 + ch] = params[n * 9 + q * 3 + ch];
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    gl.pixelStorei(gl.UNPACK_COLORSPACE_CONVERSION_WEBGL, gl.NONE);
    const tRhoD = texture(gl, gl.RGBA32F, gl.RGBA, gl.FLOAT, rowWidth, rows, planes[0]);
    const tRhoS = texture(gl, gl.RGBA32F, gl.RGBA, gl.FLOAT, rowWidth, rows, planes[1]);
    const tAlpha = texture(gl, gl.RGBA32F, gl.RGBA, gl.FLOAT, rowWidth, rows, planes[2]);
    // The distinct inks of the ink map (RGBA bytes) and each pixel's index among them.
    const listBytes = bytesOf(d.ink_list), indexBytes = bytesOf(d.ink_index);
    const distinct = d.distinct, npx = d.width * d.height;
    const list = new Uint32Array(listBytes.buffer, listBytes.byteOffset, distinct);
    const index = d.index_bytes === 2
      ? Uint32Array.from(new Uint16Array(indexBytes.buffer, indexBytes.byteOffset, npx))
      : new Uint32Array(indexBytes.buffer, indexBytes.byteOffset, npx);
    let tInks = null, tInkList = null, tIndex = null, inkRow = 1, inkRows = 1;
    if (twoPass) {
      inkRow = Math.min(distinct, 1024);
      inkRows = Math.ceil(distinct / inkRow);
      if (inkRows > maxTex) throw new Error('the ink map has too many distinct inks for this GPU');
      const padded = new Uint32Array(inkRow * inkRows);
      padded.set(list);
      tInkList = texture(gl, gl.RGBA8UI, gl.RGBA_INTEGER, gl.UNSIGNED_BYTE, inkRow, inkRows,
                         new Uint8Array(padded.buffer));
      tIndex = texture(gl, gl.R32UI, gl.RED_INTEGER, gl.UNSIGNED_INT, d.width, d.height, index);
    } else {
      const words = new Uint32Array(npx);
      for (let i = 0; i < npx; i++) words[i] = list[index[i]];
      tInks = texture(gl, gl.RGBA8UI, gl.RGBA_INTEGER, gl.UNSIGNED_BYTE, d.width, d.height,
                      new Uint8Array(words.buffer));
    }
    const tLocate = texture(gl, gl.RG32F, gl.RG, gl.FLOAT, 256, 4, locateTable(d.levels));
    const A = d.alphas, F = d.frames;
    const diffuse = floatsOf(d.diffuse), spec = floatsOf(d.spec);
    const specRow = new Float32Array(A * 4);
    const tSpec = texture(gl, gl.RGBA32F, gl.RGBA, gl.FLOAT, A, 1, specRow);

    // Float render targets: the samples' appearances (pass 1) and the inks' (pass 2).
    function target(width, height) {
      const t = texture(gl, gl.RGBA32F, gl.RGBA, gl.FLOAT, width, height, null);
      const fb = gl.createFramebuffer();
      gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, t, 0);
      const ok = gl.checkFramebufferStatus(gl.FRAMEBUFFER) === gl.FRAMEBUFFER_COMPLETE;
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      if (!ok) throw new Error('float render targets are incomplete');
      return { t, fb };
    }
    let pSamples = null, pInks = null, pShow = null, pSingle = null, tgSamples = null, tgInks = null;
    const samplesPass = twoPass && distinct * 16 >= K;
    if (twoPass) {
      if (samplesPass) {
        tgSamples = target(rowWidth, rows);
        pSamples = program(gl, PASS1);
      }
      tgInks = target(inkRow, inkRows);
      pInks = program(gl, passInks(samplesPass));
      pShow = program(gl, PASS_SHOW);
    } else {
      pSingle = program(gl, PASS_SINGLE);
    }

    const quad = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, quad);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, -1, 1, -1, -1, 1, 1, 1]), gl.STATIC_DRAW);
    const vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 2, gl.FLOAT, false, 0, 0);

    function bindAppearance(prog, unit) {
      const u = prog.u;
      const tex = [[tRhoD, 'uRhoD'], [tRhoS, 'uRhoS'], [tAlpha, 'uAlpha'], [tSpec, 'uSpec']];
      tex.forEach(([t, name], i) => {
        gl.activeTexture(gl.TEXTURE0 + unit + i);
        gl.bindTexture(gl.TEXTURE_2D, t);
        gl.uniform1i(u[name], unit + i);
      });
      gl.uniform3fv(u.uDiffuse, state.diffuse);
      gl.uniform1f(u.uLogA0, d.log_a0);
      gl.uniform1f(u.uLogStep, d.log_step);
      gl.uniform1i(u.uAlphas, A);
      gl.uniform1i(u.uRowWidth, rowWidth);
    }

    const dense = d.dense_half_angles, hMin = dense[0], hMax = dense[F - 1];
    const state = { h: hMin, stops: 0, diffuse: new Float32Array(3) };

    // D and S at h: linear between the two dense frames around it (exact on a dense frame).
    function tablesAt(h) {
      // the dense frames need not be evenly spaced: the last one at or below h
      let lo = 0, hi = F - 1;
      while (hi - lo > 1) {
        const mid = (lo + hi) >> 1;
        if (dense[mid] <= h) lo = mid; else hi = mid;
      }
      const f = Math.min(lo, Math.max(F - 2, 0)), f1 = Math.min(f + 1, F - 1);
      const span = dense[f1] - dense[f];
      const u = F > 1 && span > 0 ? Math.min(Math.max((h - dense[f]) / span, 0), 1) : 0;
      for (let ch = 0; ch < 3; ch++)
        state.diffuse[ch] = diffuse[f * 3 + ch] * (1 - u) + diffuse[f1 * 3 + ch] * u;
      for (let i = 0; i < A; i++)
        for (let ch = 0; ch < 3; ch++)
          specRow[i * 4 + ch] = spec[(f * A + i) * 3 + ch] * (1 - u) + spec[(f1 * A + i) * 3 + ch] * u;
      gl.bindTexture(gl.TEXTURE_2D, tSpec);
      gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, A, 1, gl.RGBA, gl.FLOAT, specRow);
      return { f, u, f1 };
    }

    function bind(prog, unit, name, t) {
      gl.activeTexture(gl.TEXTURE0 + unit);
      gl.bindTexture(gl.TEXTURE_2D, t);
      gl.uniform1i(prog.u[name], unit);
    }
    function bindBlend(prog, unit) {
      bind(prog, unit, 'uLocate', tLocate);
      gl.uniform4i(prog.u.uCounts, d.levels[0].length, d.levels[1].length, d.levels[2].length,
                   d.levels[3].length);
    }
    function bindShow(prog) {
      gl.uniform1i(prog.u.uHeight, d.height);
      gl.uniform1f(prog.u.uGain, Math.pow(2, state.stops));
    }

    function draw() {
      const at = tablesAt(state.h);
      gl.bindVertexArray(vao);
      if (twoPass) {
        if (samplesPass) {
          gl.bindFramebuffer(gl.FRAMEBUFFER, tgSamples.fb);
          gl.viewport(0, 0, rowWidth, rows);
          gl.useProgram(pSamples.p);
          bindAppearance(pSamples, 0);
          gl.drawArrays(gl.TRIANGLE_STRIP, 0, 4);
        }
        gl.bindFramebuffer(gl.FRAMEBUFFER, tgInks.fb);
        gl.viewport(0, 0, inkRow, inkRows);
        gl.useProgram(pInks.p);
        if (samplesPass) {
          bind(pInks, 0, 'uAppear', tgSamples.t);
          gl.uniform1i(pInks.u.uRowWidth, rowWidth);
        } else {
          bindAppearance(pInks, 4);
        }
        bindBlend(pInks, 1);
        bind(pInks, 2, 'uInkList', tInkList);
        gl.uniform1i(pInks.u.uInkRow, inkRow);
        gl.drawArrays(gl.TRIANGLE_STRIP, 0, 4);

        gl.bindFramebuffer(gl.FRAMEBUFFER, null);
        gl.viewport(0, 0, d.width, d.height);
        gl.useProgram(pShow.p);
        bind(pShow, 0, 'uIndex', tIndex);
        bind(pShow, 1, 'uInkAppear', tgInks.t);
        gl.uniform1i(pShow.u.uInkRow, inkRow);
        bindShow(pShow);
        gl.drawArrays(gl.TRIANGLE_STRIP, 0, 4);
      } else {
        gl.viewport(0, 0, d.width, d.height);
        gl.useProgram(pSingle.p);
        bindAppearance(pSingle, 0);
        bindBlend(pSingle, 4);
        bind(pSingle, 5, 'uInks', tInks);
        bindShow(pSingle);
        gl.drawArrays(gl.TRIANGLE_STRIP, 0, 4);
      }
      showGeometry(at);
    }

    // ---- the controls ----
    const slider = document.getElementById('gp-half-angle');
    const exposure = document.getElementById('gp-exposure');
    const readout = document.getElementById('gp-readout');
    const play = document.getElementById('gp-play');
    const light = document.getElementById('gp-diagram-light');
    const view = document.getElementById('gp-diagram-view');
    const print = document.getElementById('gp-diagram-print');
    const STEPS = 1000;

    function lerpAngle(arr, at) { return arr[at.f] * (1 - at.u) + arr[at.f1] * at.u; }
    function ray(el, deg, tilt) {
      if (!el) return;
      const r = (deg + tilt) * Math.PI / 180;
      el.setAttribute('x2', (60 + 48 * Math.sin(r)).toFixed(1));
      el.setAttribute('y2', (64 - 48 * Math.cos(r)).toFixed(1));
    }
    function showGeometry(at) {
      const tl = lerpAngle(d.light_deg, at), tv = lerpAngle(d.view_deg, at);
      // In the print's frame the print is level. On screen the world stays put: in the tilt
      // scenario the print's normal turns by the half angle (light and view stay fixed).
      const tilt = d.scenario === 'tilt' ? state.h : 0;
      ray(light, tl, tilt);
      ray(view, tv, tilt);
      if (print) print.setAttribute('transform', `rotate(${(tilt).toFixed(2)} 60 64)`);
      if (readout)
        readout.textContent = `half angle ${state.h.toFixed(2)}\u00b0 \u00b7 light ${tl.toFixed(1)}\u00b0 \u00b7 view ${tv.toFixed(1)}\u00b0 \u00b7 exposure ${state.stops >= 0 ? '+' : ''}${state.stops.toFixed(1)} stops`;
    }

    function setHalfAngle(h) {
      state.h = Math.min(Math.max(h, hMin), hMax);
      if (slider) slider.value = String(Math.round(hMax > hMin ? (state.h - hMin) / (hMax - hMin) * STEPS : 0));
      draw();
    }
    if (slider) {
      slider.min = '0';
      slider.max = String(STEPS);
      slider.step = '1';
      slider.addEventListener('input', () =>
        setHalfAngleQuiet(hMin + (hMax - hMin) * Number(slider.value) / STEPS));
    }
    function setHalfAngleQuiet(h) { state.h = Math.min(Math.max(h, hMin), hMax); draw(); }
    if (exposure)
      exposure.addEventListener('input', () => { state.stops = Number(exposure.value); draw(); });

    // Dragging across the print moves the light (or tilts the print) through the sweep.
    let dragX = null, dragH = 0;
    canvas.addEventListener('pointerdown', (e) => {
      dragX = e.clientX; dragH = state.h; canvas.setPointerCapture(e.pointerId);
    });
    canvas.addEventListener('pointermove', (e) => {
      if (dragX === null) return;
      const w = canvas.getBoundingClientRect().width || d.width;
      setHalfAngle(dragH + (e.clientX - dragX) / w * (hMax - hMin));
    });
    const endDrag = () => { dragX = null; };
    canvas.addEventListener('pointerup', endDrag);
    canvas.addEventListener('pointercancel', endDrag);

    let playing = false, dir = 1, last = 0;
    function tick(now) {
      if (!playing) return;
      const dt = last ? (now - last) / 1000 : 0;
      last = now;
      let h = state.h + dir * dt * (hMax - hMin) / 3; // one way in 3 s
      if (h >= hMax) { h = hMax; dir = -1; }
      if (h <= hMin) { h = hMin; dir = 1; }
      setHalfAngle(h);
      requestAnimationFrame(tick);
    }
    if (play)
      play.addEventListener('click', () => {
        playing = !playing;
        play.textContent = playing ? 'Pause' : 'Play';
        last = 0;
        if (playing) requestAnimationFrame(tick);
      });

    // ---- the scripting interface ----
    api.twoPass = twoPass;
    api.distinctInks = distinct;
    api.samplesPass = samplesPass;
    api.renderer = gl.getParameter(gl.RENDERER);
    api.range = [hMin, hMax];
    api.frames = d.viewing_half_angles;
    api.setHalfAngle = setHalfAngle;
    api.setExposure = (stops) => { state.stops = stops; draw(); };
    api.halfAngle = () => state.h;
    // The canvas's pixels, RGBA, rows top to bottom like the PNGs of glossprint render.
    api.readPixels = () => {
      const w = d.width, h = d.height, px = new Uint8Array(w * h * 4), out = new Uint8Array(w * h * 4);
      gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
      for (let y = 0; y < h; y++) out.set(px.subarray((h - 1 - y) * w * 4, (h - y) * w * 4), y * w * 4);
      return { width: w, height: h, data: out };
    };
    // Frames per second over n frames of requestAnimationFrame, each at a new half angle; and
    // the time of a draw alone, waited for with a one-pixel read.
    api.frameRate = (n) => new Promise((resolve) => {
      let i = 0, t0 = 0;
      const one = new Uint8Array(4);
      function step(now) {
        if (i === 0) t0 = now;
        if (i === n) {
          const fps = n * 1000 / (now - t0);
          const s = performance.now();
          for (let j = 0; j < 10; j++) { setHalfAngle(hMin + (hMax - hMin) * j / 9); gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, one); }
          resolve({ fps, drawMs: (performance.now() - s) / 10, frames: n });
          return;
        }
        setHalfAngle(hMin + (hMax - hMin) * (0.5 + 0.5 * Math.sin(i / 10)));
        i++;
        requestAnimationFrame(step);
      }
      requestAnimationFrame(step);
    });
    setHalfAngle(hMin);
    if (status) status.textContent = '';
    return api;
  }

  api.ready = new Promise((resolve) => {
    const go = () => {
      try { resolve(start()); } catch (e) { fail(e.message); resolve(api); }
    };
    if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', go);
    else go();
  });
})();
