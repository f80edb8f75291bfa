/* SPDX-License-Identifier: MIT */
/*
 * The PDF job's slug (gp_separate_config.slug): a strip below the bleed, outside the TrimBox
 * and the BleedBox, that tells the shop what the job is: its title, the press profile and
 * condition, the ink limit, the white's name and the date. PDF/X-4 (ISO 15930-7, 6.3) asks for
 * every font to be embedded, so the text is set in a font drawn in the file itself: a Type 3
 * font (PDF 1.6, 5.5.4) of stroked capitals on a 4 x 6 grid, with the standard glyph names
 * of its codes (32 to 126) in /Differences, from which text extractors (pdftotext) take the
 * characters. Lower case is drawn as upper case; a character without a drawing is a box, and
 * anything outside printable ASCII is written as '?'.
 */
#include "press/sep_slug.h"

#include <string.h>

/* Glyph space: a grid unit is 10, the capitals 60 high, every glyph 60 wide with its gap; the
 * font matrix makes 100 units one text-space unit. */
#define SLUG_ADVANCE 60
#define SLUG_LINES 5
/* The text's largest size and the margin around it, in points. */
#define SLUG_FONT_PT 4.5
#define SLUG_MARGIN_PT 4.0
/* A line's most characters (a longer one is cut). */
#define SLUG_LINE_MAX 160

/* The standard glyph names (PDF 1.6, Appendix D) of codes 32 to 126. */
static const char *const glyph_names[95] = {"space",       "exclam",
                                            "quotedbl",    "numbersign",
                                            "dollar",      "percent",
                                            "ampersand",   "quotesingle",
                                            "parenleft",   "parenright",
                                            "asterisk",    "plus",
                                            "comma",       "hyphen",
                                            "period",      "slash",
                                            "zero",        "one",
                                            "two",         "three",
                                            "four",        "five",
                                            "six",         "seven",
                                            "eight",       "nine",
                                            "colon",       "semicolon",
                                            "less",        "equal",
                                            "greater",     "question",
                                            "at",          "A",
                                            "B",           "C",
                                            "D",           "E",
                                            "F",           "G",
                                            "H",           "I",
                                            "J",           "K",
                                            "L",           "M",
                                            "N",           "O",
                                            "P",           "Q",
                                            "R",           "S",
                                            "T",           "U",
                                            "V",           "W",
                                            "X",           "Y",
                                            "Z",           "bracketleft",
                                            "backslash",   "bracketright",
                                            "asciicircum", "underscore",
                                            "grave",       "a",
                                            "b",           "c",
                                            "d",           "e",
                                            "f",           "g",
                                            "h",           "i",
                                            "j",           "k",
                                            "l",           "m",
                                            "n",           "o",
                                            "p",           "q",
                                            "r",           "s",
                                            "t",           "u",
                                            "v",           "w",
                                            "x",           "y",
                                            "z",           "braceleft",
                                            "bar",         "braceright",
                                            "asciitilde"};

/* Each drawn glyph as polylines on the grid (x 0-4, y 0-6 up from the baseline), a point a
 * pair of digits, polylines apart by '|'. Codes 32 to 96; 97 to 122 are drawn as 65 to 90. */
static const char *
glyph_strokes(int code)
{
    static const char *const shapes[65] = {
        "",                                                /* space */
        "26 22|20 21",                                     /* ! */
        "16 14|36 34",                                     /* " */
        "10 16|30 36|02 42|04 44",                         /* # */
        NULL,                                              /* $ */
        "05 16|00 46|30 41",                               /* % */
        NULL,                                              /* & */
        "26 24",                                           /* ' */
        "36 25 21 30",                                     /* ( */
        "16 25 21 10",                                     /* ) */
        "13 33|22 24|12 34|14 32",                         /* * */
        "03 43|25 21",                                     /* + */
        "21 20 10",                                        /* , */
        "03 43",                                           /* - */
        "10 11 21 20 10",                                  /* . */
        "00 46",                                           /* / */
        "00 06 46 40 00|06 40",                            /* 0 */
        "15 26 20|00 40",                                  /* 1 */
        "05 16 36 45 44 00 40",                            /* 2 */
        "05 16 36 45 44 33 13|33 42 41 30 10 01",          /* 3 */
        "30 36 02 42",                                     /* 4 */
        "46 06 04 34 43 41 30 00",                         /* 5 */
        "45 36 16 05 01 10 30 41 42 33 03",                /* 6 */
        "06 46 20",                                        /* 7 */
        "13 04 05 16 36 45 44 33 13 02 01 10 30 41 42 33", /* 8 */
        "01 10 30 41 45 36 16 05 04 13 43",                /* 9 */
        "11 21|15 25",                                     /* : */
        "15 25|21 20 10",                                  /* ; */
        "45 03 41",                                        /* < */
        "02 42|04 44",                                     /* = */
        "05 43 01",                                        /* > */
        "05 16 36 45 44 23 22|20 21",                      /* ? */
        NULL,                                              /* @ */
        "00 04 26 44 40|03 43",                            /* A */
        "00 06 36 45 44 33 03|33 42 41 30 00",             /* B */
        "45 36 16 05 01 10 30 41",                         /* C */
        "00 06 26 44 42 20 00",                            /* D */
        "46 06 00 40|03 33",                               /* E */
        "46 06 00|03 33",                                  /* F */
        "45 36 16 05 01 10 30 41 43 23",                   /* G */
        "00 06|40 46|03 43",                               /* H */
        "06 46|26 20|00 40",                               /* I */
        "46 41 30 10 01",                                  /* J */
        "00 06|46 02|13 40",                               /* K */
        "06 00 40",                                        /* L */
        "00 06 23 46 40",                                  /* M */
        "00 06 40 46",                                     /* N */
        "10 01 05 16 36 45 41 30 10",                      /* O */
        "00 06 36 45 44 33 03",                            /* P */
        "10 01 05 16 36 45 41 30 10|22 40",                /* Q */
        "00 06 36 45 44 33 03|23 40",                      /* R */
        "45 36 16 05 04 13 33 42 41 30 10 01",             /* S */
        "06 46|26 20",                                     /* T */
        "06 01 10 30 41 46",                               /* U */
        "06 20 46",                                        /* V */
        "06 10 23 30 46",                                  /* W */
        "06 40|00 46",                                     /* X */
        "06 23 46|23 20",                                  /* Y */
        "06 46 00 40",                                     /* Z */
        "36 16 10 30",                                     /* [ */
        "06 40",                                           /* \ */
        "16 36 30 10",                                     /* ] */
        "14 26 34",                                        /* ^ */
        "00 40",                                           /* _ */
        "16 25",                                           /* ` */
    };
    if (code >= 'a' && code <= 'z')
        code -= 'a' - 'A';
    if (code >= 32 && code <= 96)
        return shapes[code - 32] ? shapes[code - 32] : "00 06 46 40 00";
    return "00 06 46 40 00"; /* { | } ~: a box */
}

/* Writes one glyph's procedure as stream object `num`. */
static gp_status
write_glyph(gp__pdf *pdf, int num, int code)
{
    /* d1: the glyph sets no colour, so it strokes in the text's own; its box has room for the
     * strokes' round ends */
    char ops[768];
    size_t n =
        (size_t)snprintf(ops, sizeof ops, "%d 0 -5 -5 45 65 d1\n6 w 1 J 1 j\n", SLUG_ADVANCE);
    const char *s = glyph_strokes(code);
    bool first = true;
    for (; *s && n + 32 < sizeof ops; s++) {
        if (*s == '|') {
            n += (size_t)snprintf(ops + n, sizeof ops - n, "S\n");
            first = true;
        } else if (s[0] >= '0' && s[0] <= '9' && s[1] >= '0' && s[1] <= '9') {
            n += (size_t)snprintf(ops + n, sizeof ops - n, "%d %d %s\n", (s[0] - '0') * 10,
                                  (s[1] - '0') * 10, first ? "m" : "l");
            first = false;
            s++;
        }
    }
    if (!first)
        n += (size_t)snprintf(ops + n, sizeof ops - n, "S\n");
    return gp__pdf_small_stream(pdf, num, "", ops, n);
}

gp_status
gp__sep_slug_font(gp__pdf *pdf, int font)
{
    /* a glyph object per drawing: lower case shares its capital's */
    int procs[95];
    gp_status st = GP_OK;
    for (int c = 32; c <= 126; c++) {
        if (c >= 'a' && c <= 'z') {
            procs[c - 32] = procs[c - 'a' + 'A' - 32];
            continue;
        }
        procs[c - 32] = gp__pdf_reserve(pdf);
        if (st == GP_OK)
            st = write_glyph(pdf, procs[c - 32], c);
    }
    int charprocs = gp__pdf_reserve(pdf);
    gp__pdf_obj_begin(pdf, charprocs);
    gp__pdf_printf(pdf, "<<");
    for (int c = 32; c <= 126; c++)
        gp__pdf_printf(pdf, "%s/%s %d 0 R", (c - 32) % 6 ? " " : "\n", glyph_names[c - 32],
                       procs[c - 32]);
    gp__pdf_printf(pdf, "\n>>");
    gp__pdf_obj_end(pdf);
    gp__pdf_obj_begin(pdf, font);
    gp__pdf_printf(pdf,
                   "<< /Type /Font /Subtype /Type3 /Name /GPSlug /FontBBox [-5 -5 45 65]\n"
                   "/FontMatrix [0.01 0 0 0.01 0 0] /CharProcs %d 0 R /Resources << >>\n"
                   "/FirstChar 32 /LastChar 126 /Widths [",
                   charprocs);
    for (int c = 32; c <= 126; c++)
        gp__pdf_printf(pdf, "%s%d", (c - 32) % 24 ? " " : "\n", SLUG_ADVANCE);
    gp__pdf_printf(pdf, "]\n/Encoding << /Type /Encoding /Differences [32");
    for (int c = 32; c <= 126; c++)
        gp__pdf_printf(pdf, "%s/%s", (c - 32) % 8 ? " " : "\n", glyph_names[c - 32]);
    gp__pdf_printf(pdf, "] >> >>");
    gp__pdf_obj_end(pdf);
    return st;
}

/* Appends `text` to `line` as a PDF string's bytes: printable ASCII, with \ ( ) escaped, and
 * '?' for anything else (a UTF-8 name's bytes too). */
static void
put_text(char *line, size_t cap, size_t *len, const char *text)
{
    for (const unsigned char *p = (const unsigned char *)text; *p; p++) {
        char c = *p >= 32 && *p <= 126 ? (char)*p : '?';
        bool esc = c == '\\' || c == '(' || c == ')';
        if (*len + (esc ? 2 : 1) + 1 >= cap)
            return;
        if (esc)
            line[(*len)++] = '\\';
        line[(*len)++] = c;
    }
    line[*len] = '\0';
}

size_t
gp__sep_slug_text(const gp_separation_info *info, const char *title, const char *date,
                  double page_w, char *ops, size_t cap)
{
    char raw[SLUG_LINES][SLUG_LINE_MAX + 1];
    char tac[32];
    snprintf(tac, sizeof tac, "%.0f%%", info->tac_percent);
    const char *press = info->press_description[0] ? info->press_description : info->press_profile;
    snprintf(raw[0], sizeof raw[0], "Job: %.150s", title);
    snprintf(raw[1], sizeof raw[1], "Press profile: %.64s%s; condition: %.50s", press,
             info->press_is_default ? " (a stand-in)" : "", info->condition);
    snprintf(raw[2], sizeof raw[2], "Ink limit: %s total area coverage (C+M+Y+K)", tac);
    snprintf(raw[3], sizeof raw[3], "%s: %.63s (%s)", info->silver ? "Silver" : "White",
             info->white_name,
             info->silver ? "1 - white" : "spot colour, printed first, under the CMYK");
    snprintf(raw[4], sizeof raw[4], "Date: %s; glossprint " GP_VERSION_STRING, date);
    size_t longest = 1;
    for (int i = 0; i < SLUG_LINES; i++)
        longest = strlen(raw[i]) > longest ? strlen(raw[i]) : longest;
    /* as large as fits the page's width, at most SLUG_FONT_PT */
    double size = (page_w - 2 * SLUG_MARGIN_PT) / (SLUG_ADVANCE / 100.0 * (double)longest);
    size = size > SLUG_FONT_PT ? SLUG_FONT_PT : size < 0.1 ? 0.1 : size;
    double slug_pt = GP_SEPARATE_SLUG_MM / 25.4 * 72;
    size_t n =
        (size_t)snprintf(ops, cap, "q 0 0 0 1 K 0 0 0 1 k BT /F0 %.3f Tf %.3f TL %.3f %.3f Td\n",
                         size, size * 1.3, SLUG_MARGIN_PT, slug_pt - SLUG_MARGIN_PT - size);
    for (int i = 0; i < SLUG_LINES && n < cap; i++) {
        char line[2 * SLUG_LINE_MAX + 2];
        size_t len = 0;
        line[0] = '\0';
        put_text(line, sizeof line, &len, raw[i]);
        n += (size_t)snprintf(ops + n, cap - n, "%s(%s) Tj\n", i ? "T* " : "", line);
    }
    if (n < cap)
        n += (size_t)snprintf(ops + n, cap - n, "ET Q\n");
    return n < cap ? n : 0;
}
