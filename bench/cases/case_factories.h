// SPDX-License-Identifier: MIT
// One factory per case file; each appends its cases (a file may hold a family, e.g. several
// turns of pure bending).
#pragma once

#include <memory>
#include <vector>

#include "bench/cases/analytic_case.h"

namespace jb {

using CaseList = std::vector<std::unique_ptr<AnalyticCase>>;

void AddPureBendingCases(CaseList* cases);
void AddCantileverTipLoadCases(CaseList* cases);
void AddRigidLinksPivotCases(CaseList* cases);
void AddPivotSpringEndMomentCases(CaseList* cases);
void AddPrismaticStopCases(CaseList* cases);
void AddCylindricalJointCases(CaseList* cases);
void AddCurvedCantileverCases(CaseList* cases);
void AddBucklingCases(CaseList* cases);
void AddElasticaCases(CaseList* cases);
void AddTwoLinkPivotCases(CaseList* cases);
void AddUniversalTwoSpringsCases(CaseList* cases);
void AddBallChainObliqueCases(CaseList* cases);
void AddShearSoftColumnCases(CaseList* cases);

}  // namespace jb
