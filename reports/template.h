/* template: the report template file (templates/NAME.yaml, `tvcert: template/1`), read against
 * the block registries of the renderers that use it.
 *
 * A template says what a report holds and in which order: the title, subtitles, the report
 * number pattern and the running-header fields, then sections, each with a title, fixed text and
 * named blocks (tables and figures).  What blocks and placeholders exist is not known here: each
 * renderer declares them in a registry (tpl_registry: its `kind:`, its blocks with their options
 * and render functions, its placeholder keys), and the caller passes the registries it renders.
 * tvcert's two are the dossier's (dos_registry, reports/dossier.c: `kind: dossier`, the default)
 * and the revision diff's (dpdf_registry, reports/diffpdf.c: `kind: diff`); kinds.h reads a
 * template against both.
 *
 * The kind decides which placeholders and blocks are known: a key or block of another registry
 * is an error at its file:line:column naming that kind and, where the registry gives one, the
 * equivalent ("campbell is a dossier block ...; did you mean 'campbell-overlay'?").
 *
 *   tvcert: template/1
 *   kind: dossier                            optional: one of the registries' kinds (default: the
 *                                            first registry given)
 *   name: regulator                          optional (default: the file name)
 *   description: ...                         optional
 *   title: "Torsional vibration survey: {engine.name}"
 *   subtitle: ["14 CFR 33.43 / CS-E 340", "Engine revision {engine.revision}"]   string or list
 *   report_number: "TVC-{matrix.name}-{engine.revision}-{report.inputs_id}"
 *   header: {engine: "{engine.name}", revision: "rev {engine.revision}"}        optional
 *   sections:
 *     - title: Scope and requirement         required; placeholders allowed
 *       level: 1                             1 (default) .. 3: heading level
 *       page_break: true                     start on a new page (default false)
 *       text: |                              optional: paragraphs separated by blank lines
 *         The survey covers {limits.survey_rpm.0} to {limits.survey_rpm.1} rev/min ...
 *       blocks:                              optional: names, or one-key maps with options
 *         - survey-range
 *         - case-pages: {kinds: [throttle, misfire, transient, extra], worst_per_pitch: true,
 *                        restricted: true, worst_per_cylinder: true,
 *                        ids: [p6-n4000]}
 *
 * A block's options are checked against its spec (tpl_opt: name, type, allowed values or range,
 * default); a block may also accept one word instead of a mapping (TPL_OPT_WORD: case-pages: all).
 *
 * Text is plain (no markup); a placeholder {key} is replaced by a value from the results (the
 * keys are the registry's, listed by tpl_keys); "{{" and "}}" are literal braces.  Every problem
 * (YAML syntax, unknown key or block, wrong type, unknown placeholder, unterminated brace) is
 * reported as file:line:column: key.path: what (got X), all at once; a placeholder's position is
 * that of its "{" in the file.
 *
 * Errors: 0 or a negative TV_E* code (TV_EINPUT bad template, TV_EIO unreadable) with every
 * message, one per line, in err. */
#ifndef TPL_TEMPLATE_H
#define TPL_TEMPLATE_H

#include "err.h"

#include <glib.h>
#include <stddef.h>

struct rpt; /* the rendering context (rpt.h); the loader only stores render functions */
typedef struct tpl_block tpl_block;

/* Draws block b (its options in b->opts) into the report being rendered; ctx is the renderer's. */
typedef void (*tpl_render_fn)(struct rpt *R, const tpl_block *b, void *ctx);

/* The type of a block option; the value lives at tpl_opt.offset in the registry's option struct. */
typedef enum tpl_opt_type {
    TPL_OPT_BOOL,     /* int, 0 or 1 */
    TPL_OPT_INT,      /* int in [min, max] */
    TPL_OPT_DOUBLE,   /* double in [min, max] */
    TPL_OPT_ENUM,     /* int: the index of the word in values */
    TPL_OPT_ENUM_SET, /* unsigned: bit i for each values[i] listed */
    TPL_OPT_TEXTS,    /* char **, NULL-terminated, freed by tpl_free (NULL: not given) */
    TPL_OPT_WORD      /* int set to 1 when the block is given as `name: WORD` (WORD = the name
                         field) or without options; any other option given as a mapping */
} tpl_opt_type;

typedef struct tpl_opt {
    const char *name;          /* key in the block's option mapping; NULL ends a list */
    tpl_opt_type type;
    size_t offset;             /* of the value in the registry's option struct */
    double def;                /* default: BOOL, INT, ENUM (an index), DOUBLE */
    double min, max;           /* INT, DOUBLE: the allowed range */
    const char *const *values; /* ENUM, ENUM_SET: the allowed words, NULL-terminated */
    const char *noun;          /* ENUM_SET, TEXTS: one element in messages ("case id") */
} tpl_opt;

typedef struct tpl_block_spec {
    const char *name;       /* in a template: "case-pages" */
    tpl_render_fn render;
    const tpl_opt *opts;    /* NULL: no options; else ended by an entry with name NULL */
    const char *equivalent; /* the block of another kind doing the same job (for hints), or NULL */
} tpl_block_spec;

/* A documented placeholder key: name and a one-line description. */
typedef struct tpl_key {
    const char *name;
    const char *what;
} tpl_key;

/* What one renderer knows: the template kind it draws, its blocks, its placeholder keys. */
typedef struct tpl_registry {
    const char *kind;             /* the value of `kind:` ("dossier") */
    const tpl_block_spec *blocks; /* in documentation order (the order of "did you mean" ties) */
    int nblocks;
    const tpl_key *keys; /* in documentation order */
    int nkeys;
    size_t opts_size;    /* of the option struct that every block's tpl_opt.offset points into */
    const char *foreign; /* why its blocks cannot be used by another kind ("it draws from one
                            result store; a diff has two") */
    const char *key_prefix; /* a key of another kind may be here with this prefix ("a.":
                               {engine.name} → {a.engine.name}); NULL: none */
    const char *listed_in;  /* where its blocks and keys are listed, for messages */
} tpl_registry;

struct tpl_block {
    const tpl_block_spec *spec; /* NULL only in a template that failed to load */
    int line, column;
    void *opts; /* the registry's option struct (opts_size bytes): defaults, then what was given */
};

typedef struct tpl_section {
    char *title; /* raw (placeholders unexpanded) */
    int level;
    int page_break;
    char **paras; /* raw paragraphs (NULL-terminated) */
    int nblocks;
    tpl_block *blocks;
    int line, column;
} tpl_section;

typedef struct tpl_template {
    char *path;
    const tpl_registry *reg; /* the kind: the registry the blocks and keys come from */
    int kind;                /* its index in the registries given to tpl_read */
    char *name;
    char *description;     /* may be NULL */
    char *title;           /* raw */
    char **subtitles;      /* raw, NULL-terminated */
    char *report_number;   /* raw pattern */
    char *header_engine;   /* raw; NULL: the renderer's default */
    char *header_revision; /* raw; NULL: the renderer's default */
    int nsec;
    tpl_section *sec;
} tpl_template;

/* Read the template at path against regs (NULL-terminated, at most 8): regs[0] is the kind of a
 * template without `kind:`; the others are known so that their blocks and keys get a message
 * naming their kind.  *out: the template (tpl_free it), NULL on error. */
int tpl_read(tpl_template **out, const char *path, const tpl_registry *const *regs, tv_err *err);
/* the same from text in memory (name is used in messages) */
int tpl_read_string(tpl_template **out, const char *name, const char *text,
                    const tpl_registry *const *regs, tv_err *err);
void tpl_free(tpl_template *t);

/* The placeholder keys of reg: returns the count; *keys points to the registry's table. */
int tpl_keys(const tpl_registry *reg, const tpl_key **keys);
int tpl_key_known(const tpl_registry *reg, const char *name);

/* Replace every {key} of raw by lookup(key, ctx) (a string owned by the callee; NULL: the key
 * has no value, an error naming `where`); "{{" / "}}" give braces.  *out: a new string the
 * caller g_free()s. */
typedef const char *(*tpl_lookup)(const char *key, void *ctx);
int tpl_expand(const char *raw, tpl_lookup lookup, void *ctx, const char *where, char **out,
               tv_err *err);

#endif
