-- servo-z handouts: pandoc Lua filter for notebooks read with --ipynb-output=all.
--
-- * Each output keeps one rendering: an image if there is one, else
--   text/latex as typeset math, else text/markdown parsed as Markdown (tables
--   become tables), else the plain text.  HTML and the other raw forms are
--   dropped.
-- * A code cell tagged "hide-input" shows only its outputs; "hide-cell"
--   removes the cell.  Every other code cell shows its source.
-- * A code cell that fits comfortably on a page (estimated) is kept in one
--   piece with its outputs, so no short cell is split across pages.
-- * Figures are sized relative to the text width: a figure 900 px wide at
--   screen resolution (9 in at 100 dpi) fills the line; smaller ones keep
--   their proportion, so every figure's lettering prints at the same size.
-- * Display math ending in \tag{N} becomes a Typst equation numbered (N),
--   since pandoc's Typst writer drops \tag.  The tag is passed to Typst as
--   an escaped string, never as code.
--
-- Safety (the notebook is untrusted input; tools/handouts/ acts on
-- what this filter reports in the file named by $SERVOZ_REPORT):
-- * Raw Typst in the input (a raw cell, a {=typst} block) is never passed
--   through: it is replaced by a visible note.
-- * A raw HTML block (in a Markdown cell or a Markdown output) is read as
--   HTML (tables, lists, emphasis) and the Markdown inside it as Markdown,
--   so its text is kept; an inline <img> is read as an image; other inline
--   HTML tags are dropped (their text is kept).
-- * An image is either one of the notebook's own (an output figure, a cell
--   attachment) or a file inside the notebook's folder (pandoc's first
--   --resource-path), named by a relative path.  URLs, absolute paths,
--   paths leaving the folder, %-escapes and missing files are replaced by a
--   placeholder and reported as "refused"; accepted files are reported as
--   "image" so that the builder can check that no symbolic link leaves the
--   folder.  The builder fails on any refusal.  (Before pandoc runs, the
--   builder has checked with stat that each such file is a regular file of
--   at most 20 MB: tools/handouts/inputs.py.)
-- * Only web links (http, https) and internal ones (#anchor) stay links; any
--   other target (javascript:, file:, data:, a relative file) becomes the
--   link's plain text, so the PDF has no link annotation a viewer could act on.
-- * A word of 60 characters or more gets a break opportunity every 10
--   characters (a zero-width space; Typst cannot break inside a word);
--   Japanese text, which breaks between any two characters, gets none.

local function strip_latex_output(text)
  local body = text:gsub("^%s*%$+", ""):gsub("%$+%s*$", "")
  body = body:gsub("^%s*\\displaystyle%s*", "")
  return body
end

local function sole_image(block)
  return block.t == "Para" and #block.content == 1 and block.content[1].t == "Image"
end

-- A generated "**Table N.M** — ..." line stays on the page of the table right after it
-- (the two are siblings in the output, so the caption's block can stick to the table).
local function keep_captions_with_tables(blocks)
  local out = {}
  for i, block in ipairs(blocks) do
    local nxt = blocks[i + 1]
    local text = block.t == "Para" and pandoc.utils.stringify(block) or ""
    if nxt and nxt.t == "Table" and (text:match("^Table %d+%.%d+") or text:match("^表 %d+%.%d+")) then
      table.insert(out, pandoc.RawBlock("typst", "#block(sticky: true)["))
      table.insert(out, block)
      table.insert(out, pandoc.RawBlock("typst", "]"))
    else
      table.insert(out, block)
    end
  end
  return out
end

local function choose_output(div)
  local image, latex, markdown, plain = nil, nil, nil, {}
  for _, block in ipairs(div.content) do
    if sole_image(block) then
      image = image or block
    elseif block.t == "RawBlock" and block.format == "latex" then
      latex = latex or block.text
    elseif block.t == "RawBlock" and block.format == "markdown" then
      markdown = markdown or block.text
    elseif block.t == "RawBlock" then
      -- text/html and friends: never shown in print
    else
      table.insert(plain, block)
    end
  end
  local content
  if image then
    content = { image }
  elseif latex then
    content = { pandoc.Para({ pandoc.Math("DisplayMath", strip_latex_output(latex)) }) }
  elseif markdown then
    content = pandoc.read(markdown, "markdown", { columns = 1000 }).blocks  -- natural column widths
  else
    content = plain
  end
  return pandoc.Div(content, div.attr)
end

local function has_tag(div, tag)
  local tags = div.attributes["tags"]
  return tags ~= nil and tags:find('"' .. tag .. '"', 1, true) ~= nil
end

local PAGE_LINES = 30     -- only short cells are kept whole, so pages stay full
local CODE_COLUMNS = 100

local function estimated_lines(blocks)
  local lines = 0
  for _, block in ipairs(blocks) do
    if block.t == "CodeBlock" then
      for line in (block.text .. "\n"):gmatch("(.-)\n") do
        lines = lines + math.max(1, math.ceil(utf8.len(line) / CODE_COLUMNS))
      end
    elseif sole_image(block) then
      local img = block.content[1]
      local w, h = tonumber(img.attributes["width"]), tonumber(img.attributes["height"])
      lines = lines + ((w and h) and math.ceil(48 * (h / w) * math.min(1, w / 900)) + 1 or 25)
    elseif block.t == "Div" then
      lines = lines + estimated_lines(block.content)
    elseif block.t == "Table" then
      lines = lines + #block.bodies[1].body + 3
    else
      lines = lines + 3
    end
  end
  return lines
end

local REPORT = os.getenv("SERVOZ_REPORT")

local function report(kind, cell, src, reason)
  if REPORT then
    local f = io.open(REPORT, "a")
    local clean = function(s) return (s:gsub("[%c]", " ")) end
    f:write(kind, "\t", cell, "\t", clean(src), "\t", clean(reason or ""), "\n")
    f:close()
  end
end

local function folder()
  local paths = PANDOC_STATE.resource_path
  return (paths and paths[1]) or "."
end

local function refusal(src)
  if src:match("^%a[%w+.-]*:") then
    return "a URL (only image files in the notebook's folder are allowed)"
  elseif src:match("^[/\\]") or src:match("^%a:") then
    return "an absolute path (only image files in the notebook's folder are allowed)"
  elseif src:find("[%%\\\0]") then
    return "a path with %-escapes or backslashes (rename the file)"
  end
  local depth = 0
  for part in src:gmatch("[^/]+") do
    if part == ".." then
      depth = depth - 1
      if depth < 0 then
        return "outside the notebook's folder (only image files in it or below are allowed)"
      end
    elseif part ~= "." then
      depth = depth + 1
    end
  end
  if depth == 0 then
    return "not a file name"
  end
  local f = io.open(folder() .. "/" .. src, "rb")
  if not f then
    return "not found in the notebook's folder " .. folder()
  end
  f:close()
  return nil
end

local function safe_cell(div, index)
  -- first read raw HTML blocks (their Markdown included), then check what results
  local function reread(el)
    for _, inline in ipairs(el.content) do
      if inline.t ~= "Str" and inline.t ~= "Space" and inline.t ~= "SoftBreak" then
        return nil
      end
    end
    local blocks = pandoc.read(pandoc.utils.stringify(el), "markdown").blocks
    if #blocks == 1 and (blocks[1].t == "Para" or blocks[1].t == "Plain") then
      el.content = blocks[1].content
      return el
    end
  end
  div = pandoc.walk_block(div, {
    RawBlock = function(raw)
      if raw.format == "html" then
        local html = pandoc.walk_block(pandoc.Div(pandoc.read(raw.text, "html").blocks),
          { Para = reread, Plain = reread })
        return html.content
      end
    end,
    RawInline = function(raw)
      -- an inline <img> is read as an image (checked below); other inline tags are dropped
      if raw.format == "html" and raw.text:match("^<[Ii][Mm][Gg][%s/>]") then
        local blocks = pandoc.read(raw.text, "html").blocks
        if #blocks == 1 and blocks[1].content then
          return blocks[1].content
        end
      end
    end,
  })
  local function note(text)
    return pandoc.Emph({ pandoc.Str("(" .. text .. ")") })
  end
  return pandoc.walk_block(div, {
    RawBlock = function(raw)
      if raw.format:lower():find("typst") then
        return pandoc.Para({ note("raw Typst not shown in the PDF") })
      end
    end,
    RawInline = function(raw)
      if raw.format:lower():find("typst") then
        return note("raw Typst not shown in the PDF")
      end
    end,
    Image = function(img)
      if pandoc.mediabag.lookup(img.src) then
        return nil  -- an output figure or an attachment: inside the notebook
      end
      local reason = refusal(img.src)
      if reason then
        report("refused", index, img.src, reason)
        return note("image not shown: " .. img.src)
      end
      report("image", index, img.src)
      return nil
    end,
  })
end

local cell_index = 0

-- A code cell tagged "eq-N" (e.g. "eq-2.3") numbers the first displayed
-- equation among its outputs (N): derived results shown by SymPy carry
-- equation numbers like the ones written in Markdown with \tag{N}.
local function number_output_equation(div)
  local tags = div.attributes["tags"] or ""
  local number = tags:match('"eq%-([%w%.]+)"')
  if not number then
    return
  end
  local done = false
  div.content = pandoc.walk_block(pandoc.Div(div.content), {
    Math = function(m)
      if done or m.mathtype ~= "DisplayMath" then
        return nil
      end
      done = true
      return pandoc.Math("DisplayMath", m.text .. " \\tag{" .. number .. "}")
    end,
  }).content
end

-- A Markdown cell that opens with a heading containing "まとめ" is the
-- notebook's summary: typeset as one box, never split across pages.  A
-- cell whose last paragraph ends with a colon (: or ：), or is a table's caption,
-- introduces what follows (a
-- figure, a table, an output): that paragraph is kept on the page of the
-- next block (Typst's sticky blocks).
local SUMMARY_BOX =
  "#block(breakable: false, width: 100%, fill: luma(244), inset: (x: 8pt, y: 6pt), radius: 3pt)["

local function has_image(div)
  local found = false
  pandoc.walk_block(pandoc.Div(div.content), {
    Image = function(img)
      found = true
      return nil
    end,
  })
  return found
end

local function layout_markdown_cell(div)
  local first = div.content[1]
  if first and first.t == "Header" and pandoc.utils.stringify(first):find("まとめ", 1, true) then
    return { pandoc.RawBlock("typst", SUMMARY_BOX), div, pandoc.RawBlock("typst", "]") }
  end
  local last = div.content[#div.content]
  local text = last and last.t == "Para" and pandoc.utils.stringify(last) or ""
  local caption = text:match("^Table %d+%.%d+") or text:match("^表 %d+%.%d+")
  if text:match(":%s*$") or text:match("：%s*$") or caption then
    -- the cell's own block is the sibling of what follows: it is the one made sticky
    -- (a sticky paragraph nested inside the cell would stick only within the cell)
    return { pandoc.RawBlock("typst", "#block(sticky: true)["), div, pandoc.RawBlock("typst", "]") }
  end
  return div
end

function Div(div)
  if div.classes:includes("output") then
    return choose_output(div)
  end
  if div.classes:includes("cell") then
    cell_index = cell_index + 1
    if div.classes:includes("code") and has_tag(div, "hide-cell") then
      return {}
    end
    div = safe_cell(div, cell_index)
    for _, block in ipairs(div.content) do  -- after safe_cell, which turns raw Typst into a note
      if block.t == "Div" and block.classes:includes("output") then
        block.content = keep_captions_with_tables(block.content)
      end
    end
  end
  if div.classes:includes("cell") and div.classes:includes("code") then
    number_output_equation(div)
    if has_tag(div, "hide-input") then
      local kept = {}
      for _, block in ipairs(div.content) do
        if block.t ~= "CodeBlock" then
          table.insert(kept, block)
        end
      end
      div.content = kept
    end
    if #div.content > 0 and estimated_lines(div.content) <= PAGE_LINES then
      -- a figure is kept on the page of its caption (the Markdown cell after it)
      local open = has_image(div) and "#block(breakable: false, sticky: true)[" or "#block(breakable: false)["
      return { pandoc.RawBlock("typst", open), div, pandoc.RawBlock("typst", "]") }
    end
    return div
  end
  if div.classes:includes("cell") and div.classes:includes("markdown") then
    return layout_markdown_cell(div)
  end
  if div.classes:includes("cell") then
    return div
  end
end

local FULL_WIDTH_PX = 900

-- Only web links and links inside the handout survive: a link to anything
-- else (javascript:, file:, data:, a relative file) becomes its plain text,
-- so the PDF holds no link annotation that a viewer could act on.
local function Link(link)
  local target = link.target
  if target:match("^[Hh][Tt][Tt][Pp][Ss]?://") or target:match("^#") then
    return nil
  end
  return link.content
end

-- Typst cannot break a line inside a word; a very long one (a hash, a
-- pasted blob) would be laid out for minutes.  A word of LONG_WORD or more
-- characters gets a break opportunity (a zero-width space) every
-- BREAK_EVERY characters.  Math, code and link targets are not words (Str)
-- and are never touched; a web address as text keeps its characters up to
-- LONG_URL, so that it stays copyable.
local LONG_WORD, BREAK_EVERY, LONG_URL = 60, 10, 1000
local BREAK = "\u{200B}"

local function Str(str)
  local text = str.text
  if #text < LONG_WORD then
    return nil
  end
  local n = utf8.len(text)
  if not n or n < LONG_WORD or (text:match("^%a[%w+.-]*://") and n <= LONG_URL) then
    return nil
  end
  -- Japanese (any CJK character) breaks between characters by itself: no
  -- zero-width space there, which would sit inside words of the PDF's text
  local cjk = false
  for _, c in utf8.codes(text) do
    if c >= 0x2E80 then
      cjk = true
      break
    end
  end
  -- separate Str elements: pandoc's Typst writer is quadratic in the length of one Str
  local out, chunk, count = {}, {}, 0
  for _, c in utf8.codes(text) do
    chunk[#chunk + 1] = utf8.char(c)
    count = count + 1
    if count % BREAK_EVERY == 0 and count < n then
      if not cjk then
        chunk[#chunk + 1] = BREAK
      end
      out[#out + 1] = pandoc.Str(table.concat(chunk))
      chunk = {}
    end
  end
  if #chunk > 0 then
    out[#out + 1] = pandoc.Str(table.concat(chunk))
  end
  return out
end

function Image(img)
  local px = tonumber(img.attributes["width"])
  img.attributes["width"] = nil
  img.attributes["height"] = nil
  if px then
    img.attributes["width"] = string.format("%d%%", math.min(100, math.floor(100 * px / FULL_WIDTH_PX + 0.5)))
  end
  return img
end

function Math(m)
  if m.mathtype ~= "DisplayMath" then
    return nil
  end
  local body, tag = m.text:match("^(.-)\\tag%{([^}]*)%}%s*$")
  if not tag then
    return nil
  end
  local doc = pandoc.Pandoc({ pandoc.Plain({ pandoc.Math("DisplayMath", body) }) })
  local typst = pandoc.write(doc, "typst"):gsub("%s+$", "")
  local label = ("(" .. tag .. ")"):gsub("[%c]", " "):gsub("\\", "\\\\"):gsub('"', '\\"')
  return pandoc.RawInline("typst",
    '#[#set math.equation(numbering: _ => "' .. label .. '"); ' .. typst .. "]")
end

-- A number and its unit stay on one line ("0.5 s", "5 %", "$T$ s"): the
-- space between them becomes a no-break space.
local UNITS = { "samples", "sample", "deg", "rad", "ms", "mV", "Hz", "dB", "s", "V", "%", "°",
                "サンプル", "桁", "倍", "行" }

local function is_unit(text)
  for _, unit in ipairs(UNITS) do
    if text:sub(1, #unit) == unit then
      local next = text:byte(#unit + 1)
      -- the word ends there: end, punctuation, or a Japanese character
      if next == nil or text:sub(#unit + 1, #unit + 1):match("%p") or next >= 0xE3 then
        return true
      end
    end
  end
  return false
end

local function keep_units_together(inlines)
  for i = 1, #inlines - 2 do
    local a, gap, b = inlines[i], inlines[i + 1], inlines[i + 2]
    local number = (a.t == "Str" and a.text:match("%d$")) or (a.t == "Math" and a.mathtype == "InlineMath")
    if number and gap.t == "Space" and b.t == "Str" and is_unit(b.text) then
      inlines[i + 1] = pandoc.Str("\u{00A0}")
    end
  end
  return inlines
end

-- Math inside a Markdown output is read after the Math pass above, so the
-- Div function runs first (bottom-up) and returns fresh Math elements that
-- pandoc then visits; order the passes explicitly:
return {
  { Div = Div },
  { Math = Math, Image = Image, Link = Link, Str = Str },
  { Inlines = keep_units_together },
}
