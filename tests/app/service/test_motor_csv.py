"""The motor list as spreadsheets and datasheets write it (issue 29): separators, units, misreadings."""

from __future__ import annotations

import pytest

from app.service.motor_csv import motors_from_csv

HEADER = "name;continuous_torque_nm;peak_torque_nm;max_speed_rpm;gear_ratio"


def test_a_thousands_separator_in_a_decimal_comma_file_is_read() -> None:
    # Before issue 29, "4.000" was 4 rpm and the check said "99999900 % short".
    motors, problems = motors_from_csv(f"{HEADER}\nEC45;0,3;2,5;4.000;100\n")
    assert not problems
    assert motors[0].max_speed_rpm == 4000.0


def test_excels_sep_line_and_tab_separated_files_are_read() -> None:
    motors, problems = motors_from_csv(f"sep=;\n{HEADER}\nEC45;0,3;2,5;6000;100\n")
    assert not problems
    assert (motors[0].continuous_torque_nm, motors[0].peak_torque_nm) == (0.3, 2.5)
    _, problems = motors_from_csv(f"sep=;\n{HEADER}\nEC45;0,3;2,5;lots;100\n")
    assert [p.field for p in problems] == ["file.line_3.max_speed_rpm"]  # the sep= line counted
    tab = HEADER.replace(";", "\t")
    motors, problems = motors_from_csv(f"{tab}\nEC45\t0,3\t2,5\t6000\t100\n")
    assert not problems
    assert motors[0].peak_torque_nm == 2.5
    motors, problems = motors_from_csv(f"{tab}\nEC45\t0.3\t2.5\t6000\t100\n")
    assert not problems
    assert motors[0].continuous_torque_nm == 0.3


def test_headers_in_words_with_units_are_read_and_converted() -> None:
    text = (
        "Name,Continuous torque (Nm),Peak torque (N*m),Max speed [rpm],Gear ratio,"
        "Gear efficiency (%),Rotor inertia (g*cm^2),Max power [W]\n"
        "EC45,0.3,2.5,6000,100,80,181,250\n"
    )
    motors, problems = motors_from_csv(text)
    assert not problems, problems
    m = motors[0]
    assert (m.continuous_torque_nm, m.peak_torque_nm, m.max_speed_rpm, m.gear_ratio) == (0.3, 2.5, 6000, 100)
    assert m.gear_efficiency == 0.8
    assert m.rotor_inertia_kg_m2 == pytest.approx(181e-7, rel=1e-12)  # 1 g*cm^2 = 1e-7 kg*m^2
    assert m.max_power_w == 250.0
    in_mnm = "name,continuous torque (mNm),peak torque (mNm),speed (rpm),ratio\nx,300,2500,6000,100\n"
    mnm, _ = motors_from_csv(in_mnm)
    assert mnm[0].peak_torque_nm == pytest.approx(2.5)


def test_a_header_naming_an_unknown_unit_is_refused_naming_it() -> None:
    text = "name,continuous_torque_nm,peak_torque_nm,max_speed_rpm,gear_ratio,Rotor inertia (lb*in^2)\n"
    _, problems = motors_from_csv(text + "x,0.3,2.5,6000,100,1\n")
    assert [p.field for p in problems] == ["file.line_1"]
    assert 'unit "lb*in^2" not known' in problems[0].message
    assert "g*cm^2" in problems[0].message


@pytest.mark.parametrize(
    ("row", "column", "quoted"),
    [
        ("EC45,0.3,2.5,40,100,", "max_speed_rpm", '"40"'),  # the gearbox output's speed
        ("EC45,0.3,2.5,6000,100,0.5", "rotor_inertia_kg_m2", '"0.5"'),  # in the contract's range
        ("EC45,0.3,2.5,6000,100,181", "rotor_inertia_kg_m2", '"181"'),  # g*cm^2 as kg*m^2, over it
    ],
)
def test_values_no_motor_has_are_refused_quoting_the_cell(row: str, column: str, quoted: str) -> None:
    header = "name,continuous_torque_nm,peak_torque_nm,max_speed_rpm,gear_ratio,rotor_inertia_kg_m2\n"
    motors, problems = motors_from_csv(f"{header}ok,0.3,2.5,6000,100,\n{row}\n")
    assert [m.name for m in motors] == ["ok"]
    assert [p.field for p in problems] == [f"file.line_3.{column}"]
    assert quoted in problems[0].message
    assert "no motor's" in problems[0].message


def test_every_refusal_quotes_the_value_it_refused() -> None:
    header = "name,continuous_torque_nm,peak_torque_nm,max_speed_rpm,gear_ratio,gear_efficiency\n"
    text = header + "a,0.3,lots,6000,100,\nb,0.3,2.5,-1,100,\nc,0.5,0.4,6000,100,\nd,0.3,2.5,6000,100,3\n"
    _, problems = motors_from_csv(text)
    assert [p.field for p in problems] == [
        "file.line_2.peak_torque_nm",
        "file.line_3.max_speed_rpm",
        "file.line_4",
        "file.line_5.gear_efficiency",
    ]
    messages = [p.message for p in problems]
    assert messages[0] == 'peak_torque_nm must be a number; the cell reads "lots"'
    assert messages[1].startswith("max_speed_rpm must be")
    assert messages[1].endswith('; the cell reads "-1"')
    assert messages[2] == (
        "continuous_torque_nm must not exceed peak_torque_nm; "
        'the row reads continuous_torque_nm "0.5", peak_torque_nm "0.4"'
    )
    assert messages[3] == 'gear_efficiency must be from 5 to 100 % (or the fraction); the cell reads "3"'
