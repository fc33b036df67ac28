"""Measurement CSV cases shared by the unit and the pipeline tests of the own-data inversion."""

HEADER = "ball_diameter_m,ball_density_kg_m3,speed_m_s,contact_time_s,K"
GOOD_ROWS = ["0.01,7800,0.3,0.0028,0.016", "0.02,7800,0.3,0.0063,0.032",
             "0.04,7800,0.3,0.0138,0.062", "0.04,7800,1.5,0.0097,0.046"]
BODY = "\n".join(GOOD_ROWS)
# name: (file text, line, column or None, fragment of the message)
MALFORMED = {
    "missing column": (HEADER.replace("speed_m_s,", "") + "\n0.01,7800,0.0028,0.016\n", 1,
                       "speed_m_s", "missing"),
    "duplicated column": (HEADER + ",K\n" + "\n".join(r + ",0.1" for r in GOOD_ROWS), 1, "K",
                          "twice"),
    "unknown column": (HEADER.replace("speed_m_s", "speed_ms") + "\n" + BODY, 1, "speed_ms",
                       "unknown"),
    "no restitution column": (HEADER.replace(",K", "") + "\n0.01,7800,0.3,0.0028\n", 1, "K",
                              "missing"),
    "non-numeric cell": (HEADER + "\n" + BODY.replace("0.0063", "6.3 ms"), 3, "contact_time_s",
                         "not a number"),
    "empty cell": (HEADER + "\n" + BODY.replace("0.02,7800", "0.02,"), 3, "ball_density_kg_m3",
                   "empty"),
    "wrong field count": (HEADER + "\n" + BODY.replace("0.0063,", ""), 3, None, "fields"),
    "empty file": ("", None, None, "empty file"),
    "comments only": ("# nothing here\n\n", None, None, "empty file"),
    "header only": ("# a comment\n" + HEADER + "\n", 2, None, "header only"),
    "K above 1": (HEADER + "\n" + BODY.replace("0.032", "1.2"), 3, "K", "(0, 1]"),
    "K as percent": (HEADER + "\n" + BODY.replace("0.032", "35"), 3, "K", "percentage"),
    "K zero": (HEADER + "\n" + BODY.replace("0.032", "0"), 3, "K", "(0, 1]"),
    "e above 1": (HEADER.replace(",K", ",e") + "\n" + BODY.replace("0.046", "1.01"), 5, "e",
                  "(0, 1]"),
    "K and e inconsistent": (HEADER + ",e\n" + "\n".join(
        [GOOD_ROWS[0] + ",0.1265", GOOD_ROWS[1] + ",0.5", *(r + "," for r in GOOD_ROWS[2:])]),
        3, "K' and 'e", "disagree"),
    "zero time": (HEADER + "\n" + BODY.replace("0.0138", "0"), 4, "contact_time_s", "> 0"),
    "negative speed": (HEADER + "\n" + BODY.replace("1.5,", "-1.5,"), 5, "speed_m_s", "> 0"),
    "zero diameter": (HEADER + "\n" + BODY.replace("0.01,7800", "0,7800"), 2, "ball_diameter_m",
                      "> 0"),
    "negative density": (HEADER + "\n" + BODY.replace("0.02,7800", "0.02,-7800"), 3,
                         "ball_density_kg_m3", "> 0"),
    # a European spreadsheet export: ';' between fields, decimal commas
    "semicolon separated": (HEADER.replace(",", ";") + "\n" + BODY.replace(",", ";").replace(
        ".", ","), 1, None, "separated by ';'"),
    "decimal comma": (HEADER + "\n" + BODY.replace("0.0063", "0,0063"), 3, None,
                      "decimal commas?"),
    "quoted decimal comma": (HEADER + "\n" + BODY.replace("0.0063", '"0,0063"'), 3,
                             "contact_time_s", "a decimal comma: write 0.0063"),
    "every K below 0.01": (HEADER + "\n" + "\n".join(
        r.rsplit(",", 1)[0] + f",{float(r.rsplit(',', 1)[1]) / 100:g}" for r in GOOD_ROWS),
        2, "K", "percentages are one cause"),
    "NaN": (HEADER + "\n" + BODY.replace("0.016", "nan"), 2, "K", "finite"),
    "infinity": (HEADER + "\n" + BODY.replace("0.0138", "inf"), 4, "contact_time_s", "finite"),
    "too few contact times": (HEADER + "\n" + "\n".join(GOOD_ROWS[:2] + [GOOD_ROWS[1]]), 2,
                              "contact_time_s", ">= 3 distinct"),
    "too few once K = 1 is out": (HEADER + "\n" + BODY.replace("0.062", "1").replace(
        "0.046", "1.0"), 2, "contact_time_s", ">= 3 distinct"),
    "bad synthetic flag": (HEADER + ",synthetic\n" + "\n".join(r + ",yes" for r in GOOD_ROWS),
                           2, "synthetic", "true or false"),
    "unterminated quote": (HEADER + "\n" + BODY + '\n"0.04,7800,1.5,0.0097,0.046\n', 6, None,
                           ""),
}



def good_csv(tmp_path, name="good.csv"):
    p = tmp_path / name
    p.write_text(HEADER + "\n" + BODY + "\n")
    return p
