/* SPDX-License-Identifier: MIT */
/*
 * Which part and channels of an OpenEXR file are read (the first non-deep part with RGB or
 * luminance channels; the default view of a multi-view file; the first layer that has them),
 * and what is said about it: the info's names and the notes on the choice.
 */
#include "formats/exr_source.h"
#include "formats/exr_select.h"

#include <string.h>

void
gp__exr_note_append(gp_image_info *info, const char *text)
{
    size_t len = strlen(info->note);
    snprintf(info->note + len, sizeof info->note - len, "%s%s", len ? "; " : "", text);
}

const char *
gp__exr_compression_name(exr_compression_t c)
{
    static const char *const names[] = {"none",  "rle", "zips", "zip",  "piz",
                                        "pxr24", "b44", "b44a", "dwaa", "dwab"};
    return (unsigned)c < sizeof names / sizeof names[0] ? names[c] : "unknown";
}

static const char *
pixel_type_name(exr_pixel_type_t t)
{
    switch (t) {
    case EXR_PIXEL_UINT:
        return "uint";
    case EXR_PIXEL_HALF:
        return "half";
    case EXR_PIXEL_FLOAT:
        return "float";
    default:
        return "unknown";
    }
}

/* ---- choosing the part and channels ---- */

static int
find_channel(const exr_attr_chlist_t *ch, const char *layer, const char *name)
{
    char full[160];
    if (layer[0])
        snprintf(full, sizeof full, "%s.%s", layer, name);
    else
        snprintf(full, sizeof full, "%s", name);
    for (int i = 0; i < ch->num_channels; i++)
        if (ch->entries[i].name.str && strcmp(ch->entries[i].name.str, full) == 0)
            return i;
    return -1;
}

/* Looks for R,G,B or Y[,RY,BY] under `layer`; true if found. */
static bool
select_in_layer(const exr_attr_chlist_t *ch, const char *layer, exr_selection *sel)
{
    int r = find_channel(ch, layer, "R"), g = find_channel(ch, layer, "G"),
        b = find_channel(ch, layer, "B");
    if (r >= 0 && g >= 0 && b >= 0) {
        sel->model = MODEL_RGB;
        sel->index[0] = r;
        sel->index[1] = g;
        sel->index[2] = b;
    } else {
        int y = find_channel(ch, layer, "Y");
        if (y < 0 && (r >= 0 || g >= 0 || b >= 0)) {
            /* Some of R, G, B: the missing ones read as 0, as OpenEXR's RGBA interface does. */
            sel->model = MODEL_RGB;
            sel->index[0] = r;
            sel->index[1] = g;
            sel->index[2] = b;
            snprintf(sel->layer, sizeof sel->layer, "%s", layer);
            return true;
        }
        if (y < 0)
            return false;
        int ry = find_channel(ch, layer, "RY"), by = find_channel(ch, layer, "BY");
        sel->model = ry >= 0 && by >= 0 ? MODEL_YC : MODEL_Y;
        sel->index[0] = y;
        sel->index[1] = sel->model == MODEL_YC ? ry : -1;
        sel->index[2] = sel->model == MODEL_YC ? by : -1;
    }
    snprintf(sel->layer, sizeof sel->layer, "%s", layer);
    return true;
}

/*
 * Chooses the channels of one part: unprefixed R,G,B (or Y), which is also the default view
 * of a multi-view part (OpenEXR's MultiView convention gives the default view's channels no
 * view prefix); else the default view's prefix; else the first layer, in file order, that has
 * them.
 */
static bool
select_channels(exr_context_t e, int part, const exr_attr_chlist_t *ch, exr_selection *sel,
                char *view, size_t view_size)
{
    view[0] = '\0';
    int32_t nviews = 0;
    const char *views[16];
    if (exr_attr_get_string_vector(e, part, "multiView", &nviews, NULL) == EXR_ERR_SUCCESS &&
        nviews > 0 && nviews <= 16 &&
        exr_attr_get_string_vector(e, part, "multiView", &nviews, views) == EXR_ERR_SUCCESS &&
        views[0])
        snprintf(view, view_size, "%s", views[0]);
    if (select_in_layer(ch, "", sel))
        return true;
    if (view[0] && strlen(view) < sizeof sel->layer && select_in_layer(ch, view, sel))
        return true;
    for (int i = 0; i < ch->num_channels; i++) {
        const char *name = ch->entries[i].name.str;
        const char *dot = name ? strrchr(name, '.') : NULL;
        if (!dot || dot == name || (size_t)(dot - name) >= sizeof sel->layer)
            continue;
        char layer[64];
        memcpy(layer, name, (size_t)(dot - name));
        layer[dot - name] = '\0';
        if (select_in_layer(ch, layer, sel))
            return true;
    }
    return false;
}

static void
list_channels(const exr_attr_chlist_t *ch, char *out, size_t size)
{
    out[0] = '\0';
    size_t len = 0;
    for (int i = 0; i < ch->num_channels && len + 1 < size; i++) {
        snprintf(out + len, size - len, "%s%s", i ? "," : "",
                 ch->entries[i].name.str ? ch->entries[i].name.str : "?");
        len = strlen(out);
    }
}

/* Chromaticities: recorded in the info and returned (Rec.709 when absent). */
void
gp__exr_read_chromaticities(exr_context_t e, int part, gp_image_info *info, float chroma[8])
{
    static const float rec709[8] = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};
    memcpy(chroma, rec709, sizeof rec709);
    exr_attr_chromaticities_t c;
    if (exr_attr_get_chromaticities(e, part, "chromaticities", &c) != EXR_ERR_SUCCESS)
        return;
    float v[8] = {c.red_x, c.red_y, c.green_x, c.green_y, c.blue_x, c.blue_y, c.white_x, c.white_y};
    info->has_chromaticities = 1;
    memcpy(info->chromaticities, v, sizeof v);
    memcpy(chroma, v, sizeof v);
}

/* Records what was read; notes which part, view or layer when there was a choice. */
void
gp__exr_describe(gp_ctx *ctx, const char *path, exr_context_t e, const exr_attr_chlist_t *ch,
                 const exr_selection *sel, int parts, const char *view, gp_image_info *info)
{
    info->format = GP_FORMAT_OPENEXR;
    size_t len = 0;
    info->channels[0] = '\0';
    const char *types = NULL;
    bool mixed = false;
    for (int k = 0; k < 3; k++) {
        if (sel->index[k] < 0)
            continue;
        const exr_attr_chlist_entry_t *c = &ch->entries[sel->index[k]];
        snprintf(info->channels + len, sizeof info->channels - len, "%s%s", len ? "," : "",
                 c->name.str);
        len = strlen(info->channels);
        const char *tn = pixel_type_name(c->pixel_type);
        if (types && strcmp(types, tn) != 0)
            mixed = true;
        types = tn;
    }
    snprintf(info->pixel_type, sizeof info->pixel_type, "%s", mixed ? "mixed" : types);
    exr_compression_t comp = EXR_COMPRESSION_NONE;
    exr_get_compression(e, sel->part, &comp);
    snprintf(info->compression, sizeof info->compression, "%s", gp__exr_compression_name(comp));

    char text[200];
    text[0] = '\0';
    if (parts > 1) {
        const char *name = NULL, *pview = NULL;
        int32_t n;
        exr_get_name(e, sel->part, &name);
        exr_attr_get_string(e, sel->part, "view", &n, &pview);
        snprintf(text, sizeof text, "read part %d%s%s%s of %d%s%s", sel->part, name ? " '" : "",
                 name ? name : "", name ? "'" : "", parts, pview ? ", view " : "",
                 pview ? pview : "");
    } else if (view[0]) {
        snprintf(text, sizeof text, "multi-view file: read the default view '%s'", view);
    }
    if (sel->model == MODEL_RGB && (sel->index[0] < 0 || sel->index[1] < 0 || sel->index[2] < 0)) {
        size_t tl = strlen(text);
        char missing[8] = "";
        for (int k = 0; k < 3; k++)
            if (sel->index[k] < 0)
                snprintf(missing + strlen(missing), sizeof missing - strlen(missing), "%s%c",
                         missing[0] ? "," : "", "RGB"[k]);
        snprintf(text + tl, sizeof text - tl, "%sno %s channel: read as 0", tl ? ", " : "",
                 missing);
    }
    if (sel->layer[0] && strcmp(sel->layer, view) != 0) {
        size_t tl = strlen(text);
        snprintf(text + tl, sizeof text - tl, "%sread layer '%s'", tl ? ", " : "", sel->layer);
    }
    if (text[0]) {
        gp__exr_note_append(info, text);
        gp__note(ctx, path, "%s", text);
    }
}

/* Finds the first non-deep part with RGB or Y channels. */
gp_status
gp__exr_choose_part(gp_ctx *ctx, const char *path, exr_context_t e, gp__exr_source *s, int parts,
                    exr_selection *sel, const exr_attr_chlist_t **chlist, char *view,
                    size_t view_size)
{
    char found[200] = "";
    int deep = 0;
    for (int p = 0; p < parts; p++) {
        exr_storage_t storage;
        exr_result_t rv = exr_get_storage(e, p, &storage);
        if (rv != EXR_ERR_SUCCESS)
            return gp__exr_fail(ctx, path, s, rv, "no storage type");
        if (storage == EXR_STORAGE_DEEP_SCANLINE || storage == EXR_STORAGE_DEEP_TILED) {
            deep++;
            continue;
        }
        if (storage != EXR_STORAGE_SCANLINE && storage != EXR_STORAGE_TILED)
            continue;
        const exr_attr_chlist_t *ch = NULL;
        rv = exr_get_channels(e, p, &ch);
        if (rv != EXR_ERR_SUCCESS || !ch)
            return gp__exr_fail(ctx, path, s, rv, "no channel list");
        memset(sel, 0, sizeof *sel);
        sel->part = p;
        if (select_channels(e, p, ch, sel, view, view_size)) {
            *chlist = ch;
            return GP_OK;
        }
        if (!found[0])
            list_channels(ch, found, sizeof found);
    }
    if (deep == parts)
        return gp__fail(ctx, GP_ERR_UNSUPPORTED, path,
                        "deep OpenEXR images are not supported (%d deep part%s)", deep,
                        deep == 1 ? "" : "s");
    return gp__fail(ctx, GP_ERR_UNSUPPORTED, path, "no part has R,G,B or Y channels (channels: %s)",
                    found[0] ? found : "none");
}
